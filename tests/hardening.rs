//! One test per class of bad input a mutation fuzzer found (issue 17), each from a small
//! reproducer written here; big inputs are generated inside the test.

mod common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use common::{diaco, repo};

const LIU: &str = "maps/liu2017-20x20.json";

fn stderr_of(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Asserts a clean refusal: exit 2, one `error:` line containing `expected`, no panic.
fn assert_refused(output: &Output, expected: &str) {
    let stderr = stderr_of(output);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        stderr
            .lines()
            .any(|l| l.starts_with("error: ") && l.contains(expected)),
        "expected {expected:?} in {stderr}"
    );
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    fs::write(&path, text).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    path
}

fn arg(path: &Path) -> &str {
    path.to_str()
        .unwrap_or_else(|| panic!("{} is not UTF-8", path.display()))
}

/// Class 1: robot files that used to pass `diaco robot` and panic inside rapier are refused
/// by every command that reads them.
#[test]
fn physically_impossible_robots_are_refused_by_every_command() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let builtin = diaco::robot::BUILTIN_JSON;
    let cases = [
        (
            "heavy-foot.json",
            builtin.replace("\"mass_kg\": 0.05", "\"mass_kg\": 1e9"),
            "foot.mass_kg must lie in",
        ),
        (
            "far-hip.json",
            builtin.replace("[0.30, -0.20, 0.0]", "[-1e308, -0.20, 0.0]"),
            "legs.RF.hip_m",
        ),
        (
            "fat-thigh.json",
            builtin.replace("\"radius_m\": 0.025", "\"radius_m\": 18446744073709551616"),
            "thigh.radius_m",
        ),
        (
            "strong-knee.json",
            builtin.replace("\"torque_n_m\": 100.0", "\"torque_n_m\": 1e300"),
            "joints.knee.torque_n_m",
        ),
    ];
    for (name, text, expected) in cases {
        assert_ne!(
            text, builtin,
            "{name}: the reproducer must change the model"
        );
        let path = write(dir.path(), name, &text);
        assert_refused(&diaco(&["robot", "--robot", arg(&path)]), expected);
        assert_refused(
            &diaco(&["simulate", "--preset", "steering", "--robot", arg(&path)]),
            expected,
        );
        let csv = dir.path().join("gait.csv");
        assert_refused(
            &diaco(&[
                "gait",
                "--preset",
                "steering",
                "--robot",
                arg(&path),
                "--out",
                arg(&csv),
            ]),
            expected,
        );
    }
}

/// Class 1, second half: the extreme corner of what a robot file may say still simulates to
/// a status, never a panic.
#[test]
fn the_heaviest_allowed_robot_simulates_to_a_status() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let heavy = diaco::robot::BUILTIN_JSON
        .replace("\"mass_kg\": 0.05", "\"mass_kg\": 100.0")
        .replace("\"mass_kg\": 20.0", "\"mass_kg\": 0.1");
    let path = write(dir.path(), "heavy.json", &heavy);
    let output = diaco(&[
        "simulate",
        "--preset",
        "steering",
        "--robot",
        arg(&path),
        "--set",
        "duration_s=1",
        "--json",
    ]);
    assert!(output.status.success(), "{}", stderr_of(&output));
    let summary: serde_json::Value = serde_json::from_slice(&output.stdout).expect("JSON");
    let status = summary["status"].as_str().expect("a status");
    assert!(
        ["completed", "fell", "non_finite"].contains(&status),
        "{status}"
    );
}

/// Class 2: a ROS YAML of a million lines is refused at once (it used to take minutes).
#[test]
fn a_million_line_ros_yaml_is_refused_quickly() {
    let dir = tempfile::tempdir().expect("temporary directory");
    fs::copy(repo("tests/data/bad/ok.pgm"), dir.path().join("ok.pgm")).expect("copy the image");
    let mut text = fs::read_to_string(repo("tests/data/bad/bad-mode.yaml"))
        .expect("a YAML")
        .replace("mode: colourful", "mode: trinary");
    for key in 0..1_000_000 {
        text.push_str(&format!("k{key}: 1\n"));
    }
    let path = write(dir.path(), "huge.yaml", &text);
    let started = std::time::Instant::now();
    assert_refused(
        &diaco(&["plan", arg(&path)]),
        "too long for a map_server YAML",
    );
    // Not a timing assertion on speed, a guard against the old super-linear parse (minutes).
    assert!(started.elapsed().as_secs() < 20);
    let keys = write(
        dir.path(),
        "extra.yaml",
        &format!(
            "{}colour: red\n",
            text.lines().take(7).collect::<Vec<_>>().join("\n") + "\n"
        ),
    );
    assert_refused(&diaco(&["plan", arg(&keys)]), "unknown field `colour`");
}

/// Class 4: a closed or full stdout never panics.
#[test]
fn a_closed_or_full_stdout_never_panics() {
    let commands: [&[&str]; 3] = [
        &["plan", LIU, "--json"],
        &["robot"],
        &[
            "simulate",
            "--preset",
            "steering",
            "--set",
            "duration_s=0.1",
        ],
    ];
    for args in commands {
        let mut child = Command::new(env!("CARGO_BIN_EXE_diaco"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("diaco runs");
        drop(child.stdout.take());
        let output = child.wait_with_output().expect("diaco ends");
        let stderr = stderr_of(&output);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert_eq!(output.status.code(), Some(0), "{args:?}: {stderr}");
        if Path::new("/dev/full").exists() {
            let full = fs::OpenOptions::new()
                .write(true)
                .open("/dev/full")
                .expect("/dev/full opens");
            let output = Command::new(env!("CARGO_BIN_EXE_diaco"))
                .args(args)
                .current_dir(env!("CARGO_MANIFEST_DIR"))
                .stdout(full)
                .output()
                .expect("diaco runs");
            let stderr = stderr_of(&output);
            assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
            assert_eq!(output.status.code(), Some(1), "{args:?}: {stderr}");
            assert!(
                stderr.contains("error: cannot write to standard output"),
                "{args:?}: {stderr}"
            );
        }
    }
}

/// Class 5: MovingAI header lines with trailing words are refused by line.
#[test]
fn movingai_headers_with_trailing_words_are_refused() {
    let dir = tempfile::tempdir().expect("temporary directory");
    assert_headers_refused(
        dir.path(),
        &[
            (
                "type octile\nheight 8 garbage\nwidth 8\nmap\n",
                "2: unexpected \"garbage\"",
            ),
            (
                "type octile\nheight 8\nwidth 8 9 10\nmap\n",
                "3: unexpected \"9\"",
            ),
            (
                "type octile\nheight 8\nwidth 8\nmap now\n",
                "4: unexpected \"now\"",
            ),
        ],
    );
}

/// Asserts that an 8×8 open MovingAI map under each header is refused with its message.
fn assert_headers_refused(dir: &Path, cases: &[(&str, &str)]) {
    let rows = "........\n".repeat(8);
    for (header, expected) in cases {
        let path = write(dir, "header.map", &format!("{header}{rows}"));
        assert_refused(&diaco(&["plan", arg(&path)]), expected);
    }
}

/// Class 6: every numeric request has a bound that is checked before the work starts.
#[test]
fn requests_without_a_bound_are_refused() {
    assert_refused(
        &diaco(&[
            "plan", LIU, "--algo", "diaco", "--ants", "100000", "--iters", "1000000",
        ]),
        "ants must be a whole number in [1, 10000], found \"100000\"",
    );
    // Issue 26: --seeds and --jobs, each checked by its row before the map is read.
    for (flag, value, expected) in [
        (
            "--seeds",
            "9223372036854775807",
            "seeds must be a whole number in [1, 10000]",
        ),
        (
            "--seeds",
            "4294967296",
            "seeds must be a whole number in [1, 10000]",
        ),
        ("--seeds", "0", "seeds must be a whole number in [1, 10000]"),
        (
            "--jobs",
            "100000",
            "jobs must be a whole number in [1, 1024]",
        ),
        ("--jobs", "0", "jobs must be a whole number in [1, 1024]"),
    ] {
        assert_refused(
            &diaco(&["compare", "no-such-map.json", flag, value]),
            expected,
        );
    }
    assert_refused(
        &diaco(&[
            "plan", LIU, "--algo", "diaco", "--ants", "5000", "--iters", "5000",
        ]),
        "ants × iterations",
    );
    assert_refused(
        &diaco(&["simulate", "--preset", "steering", "--set", "step_s=1e-9"]),
        "step_s",
    );
    assert_refused(
        &diaco(&["simulate", "--preset", "steering", "--set", "kp=1e300"]),
        "kp",
    );
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path().join("frame.png");
    assert_refused(
        &diaco(&[
            "render",
            "--map",
            LIU,
            "--size",
            "8192x8192",
            "--out",
            arg(&out),
        ]),
        "8192",
    );
    let huge = fs::read_to_string(repo(LIU)).expect("the map").replacen(
        "\"cell_size_m\": 1.0",
        "\"cell_size_m\": 1000.0",
        1,
    );
    let map = write(dir.path(), "huge-cells.json", &huge);
    let csv = dir.path().join("gait.csv");
    assert_refused(
        &diaco(&["gait", "--map", arg(&map), "--out", arg(&csv)]),
        "cell size",
    );
}

/// A path file, a run file and a gait's CSV and JSON, as our commands write them.
struct WrittenFiles {
    path_file: PathBuf,
    run_file: PathBuf,
    gait_csv: PathBuf,
    gait_json: PathBuf,
}

/// Plans on Liu's map (a path file and a run file) and the steering gait (CSV and JSON) into
/// `dir`.
fn write_files(dir: &Path) -> WrittenFiles {
    let files = WrittenFiles {
        path_file: dir.join("path.json"),
        run_file: dir.join("run.json"),
        gait_csv: dir.join("gait.csv"),
        gait_json: dir.join("gait.json"),
    };
    let planned = diaco(&[
        "plan",
        LIU,
        "--algo",
        "diaco",
        "--ants",
        "4",
        "--iters",
        "3",
        "--out",
        arg(&files.path_file),
        "--save-run",
        arg(&files.run_file),
    ]);
    assert!(planned.status.success(), "{}", stderr_of(&planned));
    let walked = diaco(&[
        "gait",
        "--preset",
        "steering",
        "--out",
        arg(&files.gait_csv),
        "--json-out",
        arg(&files.gait_json),
    ]);
    assert!(walked.status.success(), "{}", stderr_of(&walked));
    files
}

/// Class 7: unknown and duplicate keys are refused by name in path, gait, run and
/// literature JSON.
#[test]
fn unknown_and_duplicate_keys_are_refused_by_name() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let WrittenFiles {
        path_file,
        run_file,
        gait_csv,
        gait_json,
    } = write_files(dir.path());
    let unknown = |text: &str| text.replacen('{', "{\n  \"colour\": 1,", 1);
    let duplicate = |text: &str| text.replacen('{', "{\n  \"version\": 1,", 1);
    let path_text = fs::read_to_string(&path_file).expect("path file");
    let run_text = fs::read_to_string(&run_file).expect("run file");
    let gait_text = fs::read_to_string(&gait_json).expect("gait file");
    for (edit, expected) in [
        (unknown as fn(&str) -> String, "unknown field `colour`"),
        (duplicate, "duplicate field `version`"),
    ] {
        let bad = write(dir.path(), "bad-path.json", &edit(&path_text));
        assert_refused(
            &diaco(&[
                "gait",
                "--map",
                LIU,
                "--path",
                arg(&bad),
                "--out",
                arg(&gait_csv),
            ]),
            expected,
        );
        let bad = write(dir.path(), "bad-run.json", &edit(&run_text));
        assert_refused(&diaco(&["plan", arg(&bad)]), expected);
        let bad = write(dir.path(), "bad-gait.json", &edit(&gait_text));
        assert_refused(&diaco(&["simulate", "--gait", arg(&bad)]), expected);
    }
    // Inside the run file's map, a duplicated key is seen too.
    let twice = run_text.replacen(
        "\"cell_size_m\"",
        "\"cell_size_m\": 1.0,\n    \"cell_size_m\"",
        1,
    );
    assert_ne!(twice, run_text);
    let bad = write(dir.path(), "twice-run.json", &twice);
    assert_refused(
        &diaco(&["plan", arg(&bad)]),
        "duplicate field `cell_size_m`",
    );
    // A schedule entry's motion keys are checked too.
    let extra = gait_text.replacen("\"kind\":", "\"colour\": 1,\n      \"kind\":", 1);
    let bad = write(dir.path(), "extra-motion.json", &extra);
    assert_refused(&diaco(&["simulate", "--gait", arg(&bad)]), "colour");
    let literature = fs::read_to_string(repo("tests/data/literature/liu2017-20x20.json"))
        .expect("literature map");
    let bad = write(dir.path(), "lit.json", &unknown(&literature));
    assert_refused(&diaco(&["plan", arg(&bad)]), "unknown field `colour`");
    let bad = write(
        dir.path(),
        "lit-twice.json",
        &literature.replacen('{', "{\n \"width\": 20,", 1),
    );
    assert_refused(&diaco(&["plan", arg(&bad)]), "duplicate field `width`");
}

/// The joints, links and frames of a URDF, read with a strict XML parser.
struct UrdfJoint {
    parent: String,
    child: String,
    origin: [f64; 3],
    axis: [f64; 3],
}

fn triple(text: &str) -> [f64; 3] {
    let values: Vec<f64> = text
        .split_whitespace()
        .map(|v| {
            v.parse()
                .unwrap_or_else(|e| panic!("{v:?} is not a number: {e}"))
        })
        .collect();
    values
        .try_into()
        .unwrap_or_else(|v| panic!("{v:?} is not three numbers"))
}

/// Rotates `v` about the unit `axis` by `angle` (Rodrigues).
fn rotate(axis: [f64; 3], angle: f64, v: [f64; 3]) -> [f64; 3] {
    let (s, c) = angle.sin_cos();
    let dot = axis[0] * v[0] + axis[1] * v[1] + axis[2] * v[2];
    let cross = [
        axis[1] * v[2] - axis[2] * v[1],
        axis[2] * v[0] - axis[0] * v[2],
        axis[0] * v[1] - axis[1] * v[0],
    ];
    std::array::from_fn(|i| v[i] * c + cross[i] * s + axis[i] * dot * (1.0 - c))
}

/// Class 8: the URDF is well-formed XML for a strict parser, and its chain puts every foot
/// where our forward kinematics does.
#[test]
fn urdf_is_strict_xml_and_its_kinematics_match_ours() {
    use diaco::robot::{Joint, JointAngles, Leg, Robot};
    let dir = tempfile::tempdir().expect("temporary directory");
    let urdf = dir.path().join("robot.urdf");
    let output = diaco(&["robot", "--urdf", arg(&urdf)]);
    assert!(output.status.success(), "{}", stderr_of(&output));
    let text = fs::read_to_string(&urdf).expect("URDF written");
    let document = roxmltree::Document::parse(&text).expect("strict XML");
    let root = document.root_element();
    assert_eq!(root.tag_name().name(), "robot");
    let links = root.children().filter(|n| n.has_tag_name("link")).count();
    assert_eq!(links, 17);
    let joints: Vec<(String, UrdfJoint)> = root
        .children()
        .filter(|n| n.has_tag_name("joint"))
        .map(|joint| {
            let child = |tag: &str| {
                joint
                    .children()
                    .find(|n| n.has_tag_name(tag))
                    .unwrap_or_else(|| panic!("<{tag}> in a joint"))
            };
            let axis = joint
                .children()
                .find(|n| n.has_tag_name("axis"))
                .and_then(|n| n.attribute("xyz"))
                .map_or([0.0; 3], triple);
            (
                joint.attribute("name").expect("a name").to_owned(),
                UrdfJoint {
                    parent: child("parent").attribute("link").expect("link").to_owned(),
                    child: child("child").attribute("link").expect("link").to_owned(),
                    origin: triple(child("origin").attribute("xyz").expect("xyz")),
                    axis,
                },
            )
        })
        .collect();
    assert_eq!(
        joints
            .iter()
            .filter(|(name, _)| Joint::ALL.iter().any(|j| name.ends_with(j.name())))
            .count(),
        12
    );
    let robot = Robot::builtin().expect("built-in robot");
    let configurations = [
        [0.0, 0.0, 0.0],
        [0.2, -0.5, 1.1],
        [-0.4, 0.9, 2.0],
        [0.55, 1.3, 0.3],
    ];
    for leg in Leg::ALL {
        for [swing, pitch, bend] in configurations {
            let knee_rad = bend * robot.mount(leg).knee_points.sign();
            let q = JointAngles {
                hip_swing_rad: swing,
                hip_pitch_rad: pitch,
                knee_rad,
            };
            // Walk the URDF chain from the foot up to the body: p_parent = origin + R(q) p.
            let mut link = format!("{leg}_foot");
            let mut point = [0.0; 3];
            while link != "body" {
                let (name, joint) = joints
                    .iter()
                    .find(|(_, joint)| joint.child == link)
                    .unwrap_or_else(|| panic!("a joint to {link}"));
                let angle = Joint::ALL
                    .iter()
                    .find(|j| *name == format!("{leg}_{}", j.name()))
                    .map_or(0.0, |&j| q.get(j));
                let turned = rotate(joint.axis, angle, point);
                point = std::array::from_fn(|i| joint.origin[i] + turned[i]);
                link.clone_from(&joint.parent);
            }
            let ours = robot.leg_fk(leg, q);
            for (urdf_value, our_value) in point.iter().zip([ours.x, ours.y, ours.z]) {
                assert!(
                    (urdf_value - our_value).abs() < 1e-9,
                    "{leg} at {q:?}: URDF {point:?}, ours {ours:?}"
                );
            }
        }
    }
    let mut name = Robot::builtin().expect("built-in robot");
    name.name = "a <robot> -- & \"more\"".to_owned();
    let text = diaco::robot::urdf::to_urdf(&name);
    let document = roxmltree::Document::parse(&text).expect("strict XML with any name");
    assert_eq!(
        document.root_element().attribute("name"),
        Some("a <robot> -- & \"more\"")
    );
}

/// Class 3: the map picture of a large open map is a bounded number of shapes (one per run of
/// equal colours in a row), not one per cell — what made `render-map` of a 4096 × 4096 map ask
/// the GPU for an 800 MB buffer. (A 2048² map keeps the debug-build test to seconds.)
#[test]
fn a_large_open_map_is_a_bounded_number_of_shapes() {
    use diaco::map::GridMap;
    use diaco::render::layers::{LayerSet, SceneData, compose};
    use diaco::render::map_shapes::{MapLayout, shapes};
    const SIDE: usize = 2048;
    let map = GridMap::new("open", SIDE, SIDE).expect("a legal map");
    let pheromone = vec![1.0; map.len()];
    let data = SceneData {
        pheromone: Some(&pheromone),
        initial_pheromone: Some(&pheromone),
        ..SceneData::default()
    };
    let scene = compose(&map, &data, &LayerSet::default());
    let layout = MapLayout::new(&scene, 1);
    let count = shapes(&scene, &layout).len();
    assert!(
        count < 4 * SIDE + 10_000,
        "{count} shapes for an open {SIDE}² map"
    );
}

/// Class 3: the picture of a map larger than the asked size fits that size — each pixel the
/// mean colour of a square of cells — with its path and markers still drawn. What `render-map`
/// of a 4096² map at `--size 1024x1024` draws (a 2048² map at 512 × 512 here, on the CPU
/// rasteriser, whose shapes the GPU draws the same way), and the per-cell layers it cannot
/// show there are refused before anything big is made.
#[test]
fn the_picture_of_a_large_map_fits_the_asked_size() {
    use diaco::map::{Cell, GridMap};
    use diaco::plan::colony::{CellField, cell_field};
    use diaco::plan::params::Parameters;
    use diaco::render::layers::{GOAL, LayerSet, PathStyle, Primitive, START, SceneData, compose};
    use diaco::render::map_shapes::{CellScale, fit_scale};
    use diaco::render::raster::rasterise;
    const SIDE: usize = 2048;
    let mut map = GridMap::new("open", SIDE, SIDE).expect("a legal map");
    // A wall over the left half of row 1000..1003: pixels there mix wall and free cells.
    for col in 0..SIDE / 2 {
        for row in 1000..1003 {
            map.set_blocked(Cell::new(col, row), true);
        }
    }
    let params = Parameters::for_algorithm("diaco").expect("preset");
    let tau0 = cell_field(&map, &params, CellField::InitialPheromone).expect("τ(0)");
    let diagonal: Vec<Cell> = (0..SIDE).map(|i| Cell::new(i, i)).collect();
    let data = SceneData {
        pheromone: Some(&tau0),
        optimal: Some(&diagonal),
        ..SceneData::default()
    };
    let scene = compose(&map, &data, &LayerSet::default());
    let scale = fit_scale(&scene, 512, 512);
    // 512 − 84 px of legend leave 428 px for 2048 cells: 5 cells a pixel.
    assert_eq!(scale, CellScale::CellsPerPixel(5));
    let image = rasterise(&scene, scale);
    assert!(
        image.width() <= 512 && image.height() <= 512,
        "{}x{}",
        image.width(),
        image.height()
    );
    assert_eq!(image.height(), SIDE.div_ceil(5) as u32);
    let pixel = |x: u32, y: u32| image.get_pixel(x, y).0;
    // The markers are discs 4 px in radius (not a fifth of a pixel), whole inside the map
    // although their cells are in its corners.
    assert_eq!(pixel(4, 4), START);
    let far = image.height() - 4;
    assert_eq!(pixel(far, far), GOAL);
    assert_ne!(pixel(0, 8), START, "no bigger than 4 px");
    // The optimum runs along the diagonal, at least two pixels wide.
    let (path_colour, _) = PathStyle::Optimal.stroke();
    let halfway = pixel(200, 200);
    assert!(
        halfway[..3]
            .iter()
            .zip(&path_colour[..3])
            .all(|(&a, &b)| a.abs_diff(b) < 60),
        "{halfway:?} is not the path colour {path_colour:?}"
    );
    // A pixel is the rounded mean colour of its 5 × 5 cells: at (50, 200) three rows of wall
    // and two of heat map.
    let Some(Primitive::Cells { colors }) = scene.primitives.first() else {
        panic!("the cells come first");
    };
    let block: Vec<[u8; 4]> = (1000..1005)
        .flat_map(|row| (250..255).map(move |col| colors[row * SIDE + col]))
        .collect();
    let mean: Vec<u8> = (0..4)
        .map(|channel| {
            let sum: u32 = block.iter().map(|c| u32::from(c[channel])).sum();
            ((sum + 12) / 25) as u8
        })
        .collect();
    assert_eq!(pixel(50, 200).to_vec(), mean);
    assert_ne!(pixel(50, 200), pixel(350, 200), "wall and heat map mixed");

    let dir = tempfile::tempdir().expect("temporary directory");
    let map_file = dir.path().join("open.json");
    let generated = diaco(&[
        "generate",
        "random",
        arg(&map_file),
        "--size",
        "300x300",
        "--density",
        "0",
    ]);
    assert!(generated.status.success(), "{}", stderr_of(&generated));
    let out = dir.path().join("o.png");
    for layers in ["apf", "numbers,grid"] {
        let output = diaco(&[
            "render-map",
            arg(&map_file),
            "--layers",
            layers,
            "--size",
            "200x200",
            "--out",
            arg(&out),
        ]);
        assert_refused(&output, "cannot show when the 300x300 cells");
        assert!(!out.exists());
    }
}

/// Class 9 (the accepted-garbage check of `tests/fuzz_smoke.rs`): input that the readers used
/// to read exactly as the file it was mutated from, though it says something else, is refused
/// by name.
#[test]
fn input_that_used_to_be_read_as_something_else_is_refused() {
    let dir = tempfile::tempdir().expect("temporary directory");
    assert_headers_refused(
        dir.path(),
        &[
            (
                "type octile\nHeight 8\nwidth 8\nmap\n",
                "2: unexpected header line \"Height\"",
            ),
            (
                "type octile\nheight 8\nheight 8\nwidth 8\nmap\n",
                "3: a second header line \"height\" (the first is line 2)",
            ),
        ],
    );

    // ROS: `negate` is required, as in map_server; a key without a value is refused.
    let yaml = fs::read_to_string(repo("tests/data/ros/testmap.yaml")).expect("ROS YAML");
    fs::copy(
        repo("tests/data/ros/testmap.png"),
        dir.path().join("testmap.png"),
    )
    .expect("copy");
    for (text, expected) in [
        (yaml.replace("negate: 0\n", ""), "missing field `negate`"),
        (
            yaml.replace("negate: 0", "negate:"),
            "\"negate\" has no value",
        ),
        (
            yaml.replace("mode: \"trinary\"", "mode:"),
            "\"mode\" has no value",
        ),
    ] {
        assert_ne!(text, yaml);
        let path = write(dir.path(), "edited.yaml", &text);
        assert_refused(&diaco(&["plan", arg(&path)]), expected);
    }
    // PGM: bytes after the raster, and no whitespace after the magic number.
    let pixels = [255u8; 4];
    for (bytes, expected) in [
        (
            [b"P5\n2 2\n255\n".as_slice(), &pixels, b"junk"].concat(),
            "4 bytes after the 2×2 raster",
        ),
        (
            [b"P52 2\n255\n".as_slice(), &pixels].concat(),
            "no whitespace after the magic number P5",
        ),
    ] {
        fs::write(dir.path().join("m.pgm"), bytes).expect("write PGM");
        let path = write(
            dir.path(),
            "pgm.yaml",
            &yaml.replace("testmap.png", "m.pgm"),
        );
        assert_refused(&diaco(&["plan", arg(&path)]), expected);
    }
    // Literature: an obstacle listed twice.
    let literature = fs::read_to_string(repo("tests/data/literature/liu2017-20x20.json"))
        .expect("literature map");
    let twice = literature.replacen("[\n  37,", "[\n  37,\n  37,", 1);
    assert_ne!(twice, literature);
    let path = write(dir.path(), "lit.json", &twice);
    assert_refused(
        &diaco(&["plan", arg(&path)]),
        "obstacle grid number 37 is listed twice",
    );

    // Values a file repeats from its data must agree with it.
    let files = write_files(dir.path());
    let edited = |file: &Path, edit: &dyn Fn(&mut serde_json::Value)| {
        let mut value: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(file).expect("file")).expect("JSON");
        edit(&mut value);
        write(dir.path(), "edited.json", &value.to_string())
    };
    let walk_path = |path: &Path| {
        diaco(&[
            "gait",
            "--map",
            LIU,
            "--path",
            arg(path),
            "--out",
            arg(&files.gait_csv),
        ])
    };
    let path = edited(&files.path_file, &|v| v["length"] = 99.0.into());
    assert_refused(&walk_path(&path), "\"length\" is 99.0 where its data gives");
    let path = edited(&files.path_file, &|v| {
        v["waypoints"][1]["x_m"] = 99.0.into();
    });
    assert_refused(&walk_path(&path), "\"waypoints\"[1].x_m is 99.0");
    let path = edited(&files.path_file, &|v| v["seed"] = "three".into());
    assert_refused(&walk_path(&path), "invalid type");
    let path = edited(&files.run_file, &|v| {
        v["metrics"]["best_length"] = 99.0.into();
    });
    assert_refused(
        &diaco(&["plan", arg(&path)]),
        "\"metrics\".best_length is 99.0 where its data gives",
    );
    let path = edited(&files.gait_json, &|v| {
        v["phases"][0]["feet_end_m"][0][0] = 9.0.into();
    });
    assert_refused(
        &diaco(&["simulate", "--gait", arg(&path)]),
        "\"phases\"[0].feet_end_m[0][0] is 9.0",
    );
    let path = edited(&files.gait_json, &|v| {
        v["source"]["turn_deg"] = "many".into();
    });
    assert_refused(&diaco(&["simulate", "--gait", arg(&path)]), "invalid type");
    // Leaving a repeated value out is not an edit.
    let path = edited(&files.path_file, &|v| {
        v.as_object_mut().expect("object").remove("waypoints");
    });
    let walked = walk_path(&path);
    assert!(walked.status.success(), "{}", stderr_of(&walked));
}

/// Issue 26: `--jobs` above the machine's cores runs on the cores, with a warning, and gives
/// the outcomes of one thread.
#[test]
fn jobs_above_the_cores_are_cut_to_them() {
    let compare = |jobs: &str| {
        diaco(&[
            "compare", LIU, "--seeds", "3", "--ants", "4", "--iters", "5", "--json", "--jobs", jobs,
        ])
    };
    let cut = compare("1024");
    let stderr = stderr_of(&cut);
    assert_eq!(cut.status.code(), Some(0), "{stderr}");
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    assert!(
        stderr.contains(&format!(
            "warning: --jobs 1024: this machine has {cores} cores, so {cores} threads run"
        )),
        "{stderr}"
    );
    let summary: serde_json::Value = serde_json::from_slice(&cut.stdout).expect("JSON");
    assert_eq!(summary["threads"], cores);
    let one: serde_json::Value = serde_json::from_slice(&compare("1").stdout).expect("JSON");
    for name in ["aco", "diaco", "diaco+"] {
        for field in [
            "success_rate",
            "best_length",
            "first_best_iter",
            "stable_iter",
        ] {
            assert_eq!(
                summary["algorithms"][name][field], one["algorithms"][name][field],
                "{name} {field}"
            );
        }
    }
}

/// Issue 26: an output that cannot be written (its folder is missing, or is a file) is bad
/// input, exit 2, in every subcommand that writes one.
#[test]
fn an_unwritable_output_exits_2_in_every_subcommand() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let blocker = write(dir.path(), "a-file", "");
    // `render --out-dir` makes a missing folder; below a file it cannot.
    let frames = blocker.join("frames").to_string_lossy().into_owned();
    for parent in [dir.path().join("nodir"), blocker.clone()] {
        let out = |name: &str| parent.join(name).to_string_lossy().into_owned();
        let commands: Vec<Vec<String>> = [
            vec!["plan", LIU, "--out", &out("o.json")],
            vec![
                "plan",
                LIU,
                "--algo",
                "diaco",
                "--ants",
                "3",
                "--iters",
                "2",
                "--save-run",
                &out("r.json"),
            ],
            vec!["convert", LIU, &out("o.map")],
            vec!["generate", "maze", &out("o.json"), "--size", "8x8"],
            vec![
                "compare",
                LIU,
                "--seeds",
                "1",
                "--ants",
                "3",
                "--iters",
                "2",
                "--csv",
                &out("o.csv"),
            ],
            vec!["gait", "--preset", "steering", "--out", &out("o.csv")],
            vec!["robot", "--urdf", &out("o.urdf")],
            vec![
                "simulate",
                "--preset",
                "steering",
                "--set",
                "duration_s=0.1",
                "--out",
                &out("o.csv"),
            ],
            vec![
                "simulate",
                "--preset",
                "steering",
                "--set",
                "duration_s=0.1",
                "--json-out",
                &out("o.json"),
            ],
            vec![
                "render",
                "--map",
                LIU,
                "--size",
                "32x32",
                "--out",
                &out("o.png"),
            ],
            vec![
                "render",
                "--map",
                LIU,
                "--size",
                "32x32",
                "--frames",
                "0:0:1",
                "--out-dir",
                &frames,
            ],
            vec!["render-map", LIU, "--size", "32x32", "--out", &out("o.png")],
        ]
        .into_iter()
        .map(|args| args.into_iter().map(str::to_owned).collect())
        .collect();
        for args in commands {
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let output = diaco(&args);
            let stderr = stderr_of(&output);
            assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
            assert!(
                stderr.lines().any(|line| line.starts_with("error: ")
                    && (line.contains(&*parent.to_string_lossy())
                        || line.contains(&*blocker.to_string_lossy()))),
                "{args:?}: {stderr}"
            );
        }
    }
}

/// Issue 26: a cost map written over a whole area, obstacles included, loads as the terrain
/// spec says — the obstacle's digit ignored, with a warning naming the first such cell.
#[test]
fn a_cost_under_an_obstacle_is_read_with_a_warning() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let text = r#"{"format": "diaco-map", "version": 2, "name": "costly", "width": 4,
"height": 2, "cell_size_m": 1.0, "start": [0, 0], "goal": [3, 1],
"rows": ["..@.", "...."],
"costs": ["1271", "1111"]}"#;
    let map = write(dir.path(), "costly.json", text);
    let output = diaco(&["plan", arg(&map), "--json"]);
    let stderr = stderr_of(&output);
    assert_eq!(output.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.contains("warning: ")
            && stderr.contains("line 4: \"costs\" gives the obstacle (2, 0) cost 7"),
        "{stderr}"
    );
    let null = write(
        dir.path(),
        "null.json",
        &text
            .replace("\"version\": 2", "\"version\": 1")
            .replace("\"costs\": [\"1271\", \"1111\"]", "\"costs\": null"),
    );
    assert_refused(
        &diaco(&["plan", arg(&null)]),
        "\"costs\" needs \"version\": 2",
    );
}
