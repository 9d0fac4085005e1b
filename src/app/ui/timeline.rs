//! The timelines: the planner's iterations (play, pause, step, scrub back to any iteration,
//! playback speed) and the Robot tab's walk (play, pause, step, scrub, speed, loop).

use crate::app::commands::{Command, with_keys};
use crate::app::robot::channels::Channels;
use crate::app::studio::Studio;

/// Decimals of the Robot tab's times: enough to tell two records apart at the record rate,
/// 2 before there is a walk.
pub fn time_decimals(channels: Option<&Channels>) -> usize {
    channels
        .and_then(|c| Some(c.t_s.get(1)? - c.t_s.first()?))
        .filter(|period| *period > 0.0)
        // The epsilon keeps a period of 0.009999… s at two decimals.
        .map_or(2, |period| {
            (-period.log10() - 1e-6).ceil().clamp(0.0, 6.0) as usize
        })
}

/// The timeline bar under the map views (in the compare view it plays, and Play starts, the
/// compare runs).
pub fn timeline_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    let available = studio.snapshots_available();
    ui.horizontal(|ui| {
        let playing = studio.timeline.playing || studio.planners_running();
        if ui
            .button(if playing { "Pause playback" } else { "Play" })
            .on_hover_text(with_keys(ui.ctx(), "Pause the planner, run anew when there is no current run, or play the stored iterations back", &[Command::PlayIterations]))
            .clicked()
        {
            studio.toggle_play();
        }
        if ui
            .button("|<")
            .on_hover_text(with_keys(ui.ctx(), "First iteration", &[Command::FirstIteration]))
            .clicked()
        {
            studio.timeline.shown = Some(1);
        }
        if ui
            .button("<")
            .on_hover_text(with_keys(ui.ctx(), "Previous iteration", &[Command::PreviousIteration]))
            .clicked()
        {
            studio.scrub(-1);
        }
        if ui
            .button(">")
            .on_hover_text(with_keys(ui.ctx(), "Next iteration; past the newest it runs one more", &[Command::NextIteration]))
            .clicked()
        {
            studio.scrub(1);
        }
        if ui
            .button(">|")
            .on_hover_text(with_keys(ui.ctx(), "Newest iteration", &[Command::LastIteration]))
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

/// The playback bar of the Robot tab: play, pause, step, first/last, scrub, speed and loop,
/// and the robot's pose at the playback time.
pub fn robot_timeline_ui(ui: &mut egui::Ui, studio: &mut Studio) {
    let end_s = studio.robot.shown().end_s();
    let decimals = time_decimals(studio.robot.shown().channels());
    ui.horizontal(|ui| {
        let playing = studio.robot.playback.playing;
        if ui
            .button(if playing { "Pause playback" } else { "Play" })
            .on_hover_text(with_keys(
                ui.ctx(),
                "Play or pause the walk",
                &[Command::PlayWalk],
            ))
            .clicked()
        {
            studio.robot_toggle_play();
        }
        if ui
            .button("|<")
            .on_hover_text(with_keys(ui.ctx(), "Start", &[Command::WalkStart]))
            .clicked()
        {
            studio.robot_seek(0.0);
        }
        if ui
            .button("<")
            .on_hover_text(with_keys(
                ui.ctx(),
                "One sample back; one second back",
                &[Command::WalkStepBack, Command::WalkSecondBack],
            ))
            .clicked()
        {
            studio.robot_step(-1);
        }
        if ui
            .button(">")
            .on_hover_text(with_keys(
                ui.ctx(),
                "One sample on; one second on",
                &[Command::WalkStep, Command::WalkSecondOn],
            ))
            .clicked()
        {
            studio.robot_step(1);
        }
        if ui
            .button(">|")
            .on_hover_text(with_keys(ui.ctx(), "End", &[Command::WalkEnd]))
            .clicked()
        {
            studio.robot_seek(f64::INFINITY);
        }
        let mut t_s = studio.robot.playback.t_s.min(end_s);
        ui.add_enabled_ui(end_s > 0.0, |ui| {
            // A formatter, not a rounding option: a slider that rounds writes the value back
            // every frame.
            let slider = egui::Slider::new(&mut t_s, 0.0..=end_s.max(0.0))
                .text("time (s)")
                .custom_formatter(move |value, _| format!("{value:.decimals$}"));
            if ui.add(slider).changed() {
                studio.robot_seek(t_s);
            }
        });
        ui.add(
            egui::Slider::new(
                &mut studio.robot.playback.speed,
                crate::app::robot::SPEED_RANGE,
            )
            .logarithmic(true)
            .text("x real time"),
        )
        .on_hover_text(with_keys(
            ui.ctx(),
            "Playback speed, 0.1 to 50 times real time; the keys halve and double it",
            &[Command::WalkSlower, Command::WalkFaster],
        ));
        ui.checkbox(&mut studio.robot.playback.looping, "Loop")
            .on_hover_text(with_keys(
                ui.ctx(),
                "Start over at the end",
                &[Command::WalkLoop],
            ));
    });
    let Some(state) = studio.robot.state() else {
        ui.label("No walk to play yet.");
        return;
    };
    let feet: Vec<&str> = crate::robot::Leg::ALL
        .iter()
        .filter(|leg| state.contact[leg.index()])
        .map(|leg| leg.name())
        .collect();
    // In the map's own frame, as the files give it.
    let frame = studio
        .robot
        .shown()
        .gait
        .and_then(|gait| gait.map.as_ref())
        .map_or(
            crate::map::frame::Frame::IDENTITY,
            crate::map::GridMap::frame,
        );
    let [x, y] = frame.point([state.body_m[0], state.body_m[1]]);
    let z = state.body_m[2];
    ui.monospace(format!(
        "{} t {:.decimals$} / {:.decimals$} s | body ({x:.3}, {y:.3}, {z:.3}) m | yaw {:.1} roll {:.1} pitch {:.1} deg | feet down: {}",
        if state.recorded { "simulated" } else { "planned" },
        state.t_s,
        end_s,
        frame.yaw(state.roll_pitch_yaw_rad[2]).to_degrees(),
        state.roll_pitch_yaw_rad[0].to_degrees(),
        state.roll_pitch_yaw_rad[1].to_degrees(),
        if feet.is_empty() { "none".to_owned() } else { feet.join(" ") }
    ));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sampled_every(period_s: f64) -> Channels {
        Channels {
            t_s: (0..5).map(|k| k as f64 * period_s).collect(),
            ..Channels::default()
        }
    }

    #[test]
    fn times_show_the_decimals_of_the_record_period() {
        assert_eq!(time_decimals(None), 2, "before a walk");
        assert_eq!(time_decimals(Some(&sampled_every(0.01))), 2);
        assert_eq!(time_decimals(Some(&sampled_every(0.002))), 3);
        assert_eq!(time_decimals(Some(&sampled_every(0.5))), 1);
        assert_eq!(time_decimals(Some(&Channels::default())), 2);
    }
}
