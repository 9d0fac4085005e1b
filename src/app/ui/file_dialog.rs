//! The in-app file dialog (`egui_file`): where no native dialog answers (no desktop portal:
//! Xvfb, many tiling window managers, remote X), every open, save and export chooses its file
//! here, in a window of the app. Tests drive it through its real widgets.

use std::path::{Path, PathBuf};

use egui_file::FileDialog;

use crate::app::dialogs::{DialogPurpose, DialogRequest};
use crate::app::studio::{NO_FILE_CHOSEN, Studio};

/// The in-app file dialog, while one is open.
#[derive(Default)]
pub struct InAppDialog {
    open: Option<(DialogPurpose, FileDialog)>,
}

impl InAppDialog {
    /// Whether a dialog is open.
    pub fn is_open(&self) -> bool {
        self.open.is_some()
    }

    fn dialog(request: &DialogRequest, dir: PathBuf) -> FileDialog {
        let purpose = request.purpose;
        let dialog = if purpose.is_save() {
            FileDialog::save_file()
        } else {
            FileDialog::open_file()
        };
        let mut dialog = dialog
            .id(egui::Id::unique("in-app-file-dialog"))
            .title(purpose.title())
            .initial_path(dir)
            .default_size([620.0, 440.0])
            .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO)
            .show_rename(false)
            .keep_on_top(true)
            .show_files_filter(Box::new(move |path: &Path| purpose.accepts(path)));
        if let Some(name) = request
            .suggested
            .as_deref()
            .and_then(Path::file_name)
            .and_then(|n| n.to_str())
        {
            dialog = dialog.default_filename(name);
        }
        dialog.open();
        dialog
    }

    /// Opens the dialog the studio asked for and shows the open one. When the user chose a
    /// file, it is put in [`Studio::chosen_file`] and its purpose returned, so the caller runs
    /// the action that asked again ([`Studio::resume_file_action`]).
    pub fn ui(&mut self, ctx: &egui::Context, studio: &mut Studio) -> Option<DialogPurpose> {
        if let Some(request) = studio.dialog_request.take() {
            let dir = studio
                .dialog_dir
                .clone()
                .or_else(|| {
                    let parent = studio.doc.path.as_deref()?.parent()?;
                    (!parent.as_os_str().is_empty()).then(|| parent.to_owned())
                })
                .or_else(|| std::env::current_dir().ok())
                .unwrap_or_default();
            self.open = Some((request.purpose, Self::dialog(&request, dir)));
        }
        let (purpose, dialog) = self.open.as_mut()?;
        let purpose = *purpose;
        dialog.show(ctx);
        match dialog.state() {
            egui_file::State::Open => None,
            egui_file::State::Selected => {
                let chosen = dialog.path().map(Path::to_owned);
                let folder = dialog.directory().to_owned();
                self.open = None;
                let Some(path) = chosen else {
                    studio.inform(NO_FILE_CHOSEN);
                    return None;
                };
                let path = if purpose.is_save() {
                    purpose.with_extension(path)
                } else {
                    path
                };
                studio.dialog_dir = Some(folder);
                studio.chosen_file = Some((purpose, path));
                Some(purpose)
            }
            egui_file::State::Cancelled | egui_file::State::Closed => {
                self.open = None;
                studio.inform(NO_FILE_CHOSEN);
                None
            }
        }
    }
}
