//! The iteration timeline: play, pause, step, scrub back to any iteration, playback speed.

use crate::app::studio::Studio;

/// The timeline bar under the map views.
pub fn timeline_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    let available = studio.frames_available();
    ui.horizontal(|ui| {
        let playing = studio.timeline.playing || studio.planners_running();
        if ui
            .button(if playing { "Pause playback" } else { "Play" })
            .on_hover_text("Space: pause the planner, or play the stored iterations back")
            .clicked()
        {
            studio.toggle_play();
        }
        if ui
            .button("|<")
            .on_hover_text("First iteration (Home)")
            .clicked()
        {
            studio.timeline.shown = Some(1);
        }
        if ui
            .button("<")
            .on_hover_text("Previous iteration (←)")
            .clicked()
        {
            studio.scrub(-1);
        }
        if ui
            .button(">")
            .on_hover_text("Next iteration (→); past the newest it runs one more")
            .clicked()
        {
            studio.scrub(1);
        }
        if ui
            .button(">|")
            .on_hover_text("Newest iteration (End)")
            .clicked()
        {
            studio.timeline.shown = None;
        }
        let mut shown = studio.timeline.current(available).unwrap_or(0);
        ui.add_enabled_ui(available > 0, |ui| {
            let slider = egui::Slider::new(&mut shown, 1..=available.max(1)).text("iteration");
            if ui.add(slider).changed() {
                studio.timeline.shown = Some(shown);
                studio.timeline.playing = false;
            }
        });
        ui.add(
            egui::Slider::new(&mut studio.timeline.speed, 1.0..=120.0)
                .logarithmic(true)
                .text("iterations/s"),
        )
        .on_hover_text("Playback speed");
    });
}
