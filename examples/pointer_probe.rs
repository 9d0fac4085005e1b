//! Drives the pointer of an X server (XTest) and watches its pixels, for `scripts/gui-smoke.sh`:
//! how long the app takes from a press to the painted cell on screen, and whether a quick
//! stroke paints every cell it crosses. Screen coordinates; the app's window at the origin.
//!
//! ```text
//! pointer_probe latency X0 Y0 X1 Y1 PRESSES   presses at points from (X0, Y0) to (X1, Y1)
//! pointer_probe stroke X0 Y X1 MILLIS CELLS    one drag along row Y in MILLIS, CELLS cells
//! ```

use std::error::Error;
use std::thread::sleep;
use std::time::{Duration, Instant};

use x11rb::connection::Connection;
use x11rb::protocol::xproto::{
    BUTTON_PRESS_EVENT, BUTTON_RELEASE_EVENT, ConnectionExt as _, ImageFormat, MOTION_NOTIFY_EVENT,
    Window,
};
use x11rb::protocol::xtest::ConnectionExt as _;
use x11rb::rust_connection::RustConnection;

/// How long a press may take to show before it counts as unchanged.
const PAINT_TIMEOUT: Duration = Duration::from_secs(3);

/// The X server, its root window and the fake pointer.
struct Screen {
    conn: RustConnection,
    root: Window,
}

impl Screen {
    fn open() -> Result<Self, Box<dyn Error>> {
        let (conn, screen) = x11rb::connect(None)?;
        let root = conn.setup().roots[screen].root;
        Ok(Self { conn, root })
    }

    /// Sends one fake pointer event and flushes it.
    fn fake(&self, kind: u8, button: u8, [x, y]: [i16; 2]) -> Result<(), Box<dyn Error>> {
        self.conn
            .xtest_fake_input(kind, button, 0, self.root, x, y, 0)?
            .check()?;
        self.conn.flush()?;
        Ok(())
    }

    fn move_to(&self, at: [i16; 2]) -> Result<(), Box<dyn Error>> {
        self.fake(MOTION_NOTIFY_EVENT, 0, at)
    }

    fn press(&self, at: [i16; 2]) -> Result<(), Box<dyn Error>> {
        self.fake(BUTTON_PRESS_EVENT, 1, at)
    }

    fn release(&self, at: [i16; 2]) -> Result<(), Box<dyn Error>> {
        self.fake(BUTTON_RELEASE_EVENT, 1, at)
    }

    /// The pixels of the 5 × 5 square around `[x, y]` as the server stores them (a cell of a
    /// large map is about a pixel: its edge may fall inside the pixel under the pointer).
    fn pixel(&self, [x, y]: [i16; 2]) -> Result<Vec<u8>, Box<dyn Error>> {
        let image = self
            .conn
            .get_image(ImageFormat::Z_PIXMAP, self.root, x - 2, y - 2, 5, 5, !0)?
            .reply()?;
        Ok(image.data)
    }
}

/// `count` points evenly spaced from `from` to `to`, both included.
fn points(from: [i16; 2], to: [i16; 2], count: usize) -> Vec<[i16; 2]> {
    (0..count)
        .map(|k| {
            let t = if count > 1 {
                k as f64 / (count - 1) as f64
            } else {
                0.0
            };
            let lerp = |a: i16, b: i16| (f64::from(a) + t * f64::from(b - a)).round() as i16;
            [lerp(from[0], to[0]), lerp(from[1], to[1])]
        })
        .collect()
}

/// Presses at each point and times until its pixel changes.
fn latency(screen: &Screen, targets: &[[i16; 2]]) -> Result<(), Box<dyn Error>> {
    let mut times_ms = Vec::new();
    let mut unchanged = 0;
    for &at in targets {
        screen.move_to(at)?;
        sleep(Duration::from_millis(300));
        let before = screen.pixel(at)?;
        let pressed = Instant::now();
        screen.press(at)?;
        let mut shown = None;
        while pressed.elapsed() < PAINT_TIMEOUT {
            if screen.pixel(at)? != before {
                shown = Some(pressed.elapsed());
                break;
            }
            sleep(Duration::from_millis(1));
        }
        screen.release(at)?;
        match shown {
            Some(time) => times_ms.push(time.as_secs_f64() * 1000.0),
            None => unchanged += 1,
        }
        sleep(Duration::from_millis(300));
    }
    times_ms.sort_by(f64::total_cmp);
    let Some(&max) = times_ms.last() else {
        return Err(format!("none of {} presses changed its pixel", targets.len()).into());
    };
    let median = times_ms[times_ms.len() / 2];
    println!(
        "pointer-to-paint over {} presses: median {median:.0} ms, max {max:.0} ms ({unchanged} unchanged)",
        times_ms.len()
    );
    Ok(())
}

/// Drags across `cells` along one row in `millis`, then counts the cells whose pixel changed.
fn stroke(
    screen: &Screen,
    from: [i16; 2],
    to: [i16; 2],
    millis: u64,
    cells: usize,
) -> Result<(), Box<dyn Error>> {
    let centres = points(from, to, cells);
    let before: Vec<Vec<u8>> = centres
        .iter()
        .map(|&at| screen.pixel(at))
        .collect::<Result<_, _>>()?;
    screen.move_to(from)?;
    sleep(Duration::from_millis(300));
    screen.press(from)?;
    let moves = points(from, to, 20);
    let pause = Duration::from_millis(millis) / moves.len() as u32;
    for &at in &moves {
        sleep(pause);
        screen.move_to(at)?;
    }
    screen.release(to)?;
    sleep(Duration::from_secs(2));
    let mut painted = 0;
    for (at, was) in centres.iter().zip(&before) {
        if &screen.pixel(*at)? != was {
            painted += 1;
        }
    }
    println!("stroke of {millis} ms across {cells} cells: {painted} painted");
    Ok(())
}

fn run(args: &[String]) -> Result<(), Box<dyn Error>> {
    let number = |index: usize| -> Result<i64, Box<dyn Error>> {
        let text = args.get(index).ok_or("missing argument")?;
        Ok(text.parse::<i64>().map_err(|e| format!("{text:?}: {e}"))?)
    };
    let coordinate = |index| -> Result<i16, Box<dyn Error>> { Ok(i16::try_from(number(index)?)?) };
    let count = |index| -> Result<usize, Box<dyn Error>> { Ok(usize::try_from(number(index)?)?) };
    let screen = Screen::open()?;
    match args.first().map(String::as_str) {
        Some("latency") => {
            let from = [coordinate(1)?, coordinate(2)?];
            let to = [coordinate(3)?, coordinate(4)?];
            latency(&screen, &points(from, to, count(5)?))
        }
        Some("stroke") => {
            let (x0, y, x1) = (coordinate(1)?, coordinate(2)?, coordinate(3)?);
            let millis = u64::try_from(number(4)?)?;
            stroke(&screen, [x0, y], [x1, y], millis, count(5)?)
        }
        _ => Err(
            "usage: pointer_probe latency X0 Y0 X1 Y1 PRESSES | stroke X0 Y X1 MILLIS CELLS".into(),
        ),
    }
}

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("pointer_probe: {error}");
            std::process::ExitCode::FAILURE
        }
    }
}
