//! A real quadruped from its URDF walks through the command line: `diaco simulate --robot
//! FILE.urdf --robot-config FILE.toml` and the shipped names stand and step without falling,
//! the files they write use the URDF's own joint names, and a bad config is refused with the
//! file and the reason (exit 2).

mod common;

use common::{diaco, repo};

/// `diaco simulate --preset steering` of the shipped Go1 URDF with `config` and `extra`.
fn steer_go1(config: &std::path::Path, extra: &[&str]) -> std::process::Output {
    let urdf = repo("assets/robots/go1.urdf")
        .to_string_lossy()
        .into_owned();
    let config = config.to_string_lossy().into_owned();
    let mut args = vec![
        "simulate",
        "--preset",
        "steering",
        "--robot",
        &urdf,
        "--robot-config",
        &config,
    ];
    args.extend_from_slice(extra);
    diaco(&args)
}

/// Fails with the run's error output unless it succeeded.
fn assert_ran(output: &std::process::Output) {
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
}

#[test]
fn a_go1_from_its_urdf_walks_the_steering_preset_for_a_while() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("sim.csv");
    let config = repo("assets/robots/go1.toml");
    let output = steer_go1(
        &config,
        &[
            "--set",
            "duration_s=3",
            "--json",
            "--out",
            csv.to_str().unwrap(),
        ],
    );
    assert_ran(&output);
    let summary: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(summary["fell"], false);
    let height = summary["min_body_height_m"].as_f64().unwrap();
    assert!((0.25..0.34).contains(&height), "{height}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.contains("FL_calf_joint_measured_rad"), "{header}");
    assert!(!header.contains("LF_knee"), "{header}");
}

#[test]
fn every_shipped_robot_stands_by_name() {
    for name in ["go1", "a1", "anymal_c"] {
        let output = diaco(&[
            "simulate",
            "--preset",
            "steering",
            "--robot",
            name,
            "--set",
            "duration_s=1",
            "--json",
        ]);
        assert!(
            output.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        let summary: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
        assert_eq!(summary["fell"], false, "{name}");
    }
}

#[test]
fn a_gait_of_a_urdf_robot_names_its_joints_as_the_urdf_does() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("gait.csv");
    let output = diaco(&[
        "gait",
        "--preset",
        "steering",
        "--robot",
        "anymal_c",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_ran(&output);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(
        text.lines()
            .next()
            .unwrap()
            .contains(",LF_HAA,LF_HFE,LF_KFE,")
    );
}

#[test]
fn a_bad_robot_config_names_the_file_and_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("go1.toml");
    let text = std::fs::read_to_string(repo("assets/robots/go1.toml")).unwrap();
    std::fs::write(&config, text.replace("FL_calf_joint", "FL_elbow")).unwrap();
    let output = steer_go1(&config, &[]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("go1.toml") && stderr.contains("FL_elbow"),
        "{stderr}"
    );
}
