//! One background job: a named worker thread that sends its news over a channel and wakes the
//! UI when it does. The UI drains the news each frame and never joins or waits; dropping the
//! job cancels it (a flag the work reads, and a closed channel its next send sees). Every
//! worker of the app — planner, gait check, simulation, statistics, frame export — is one.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, Sender, TryRecvError};

/// Asks the UI to repaint (egui's `request_repaint` in the app, nothing in tests).
pub type Wake = Arc<dyn Fn() + Send + Sync>;

/// The worker's side of a job: sends news, tells whether the job was cancelled.
pub struct Reporter<News> {
    sender: Sender<News>,
    cancel: Arc<AtomicBool>,
    wake: Wake,
}

impl<News> Reporter<News> {
    /// Sends `news` and wakes the UI. `false` once the job was dropped or cancelled: the work
    /// should stop then.
    pub fn send(&self, news: News) -> bool {
        let delivered = self.sender.send(news).is_ok();
        (self.wake)();
        delivered && !self.cancelled()
    }

    /// Whether the UI cancelled the job (or dropped it).
    pub fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// The UI's side of a job.
pub struct Job<News> {
    news: Receiver<News>,
    cancel: Arc<AtomicBool>,
    ended: bool,
}

impl<News> std::fmt::Debug for Job<News> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Job")
            .field("ended", &self.ended)
            .finish_non_exhaustive()
    }
}

impl<News: Send + 'static> Job<News> {
    /// Runs `work` on a thread named `diaco-{name}`; `wake` is called after each news and when
    /// the work returns. The error says which thread could not start.
    pub fn spawn(
        name: &str,
        wake: Wake,
        work: impl FnOnce(&Reporter<News>) + Send + 'static,
    ) -> Result<Self, String> {
        Self::spawn_with_flag(name, wake, Arc::default(), work)
    }

    /// [`Job::spawn`] with a cancel flag of the caller's, for work that reads a flag of its
    /// own (a batch of runs).
    pub fn spawn_with_flag(
        name: &str,
        wake: Wake,
        cancel: Arc<AtomicBool>,
        work: impl FnOnce(&Reporter<News>) + Send + 'static,
    ) -> Result<Self, String> {
        let (sender, news) = mpsc::channel();
        let reporter = Reporter {
            sender,
            cancel: Arc::clone(&cancel),
            wake,
        };
        std::thread::Builder::new()
            .name(format!("diaco-{name}"))
            .spawn(move || {
                work(&reporter);
                (reporter.wake)();
            })
            .map_err(|e| format!("could not start the {name} thread: {e}"))?;
        Ok(Self {
            news,
            cancel,
            ended: false,
        })
    }
}

impl<News> Job<News> {
    /// Every news sent since the last call, oldest first.
    pub fn drain(&mut self) -> Vec<News> {
        let mut drained = Vec::new();
        loop {
            match self.news.try_recv() {
                Ok(news) => drained.push(news),
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => {
                    self.ended = true;
                    break;
                }
            }
        }
        drained
    }

    /// Whether the work has returned and its last news was drained.
    pub fn has_ended(&self) -> bool {
        self.ended
    }

    /// Asks the work to stop at its next check of [`Reporter::cancelled`].
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }
}

impl<News> Drop for Job<News> {
    /// A dropped job is cancelled; its thread is not joined, so the UI never waits for it.
    fn drop(&mut self) {
        self.cancel();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, Instant};

    fn drain_until_ended<T>(job: &mut Job<T>) -> Vec<T> {
        let deadline = Instant::now() + Duration::from_secs(10);
        let mut all = Vec::new();
        while !job.has_ended() && Instant::now() < deadline {
            all.extend(job.drain());
            std::thread::sleep(Duration::from_millis(1));
        }
        all
    }

    #[test]
    fn news_arrive_in_order_and_the_job_ends() {
        let woken = Arc::new(std::sync::atomic::AtomicUsize::new(0));
        let counter = Arc::clone(&woken);
        let wake: Wake = Arc::new(move || {
            counter.fetch_add(1, Ordering::Relaxed);
        });
        let mut job = Job::spawn("test", wake, |reporter| {
            for k in 0..5 {
                reporter.send(k);
            }
        })
        .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(drain_until_ended(&mut job), vec![0, 1, 2, 3, 4]);
        assert!(
            woken.load(Ordering::Relaxed) >= 6,
            "a wake per news and one at the end"
        );
    }

    #[test]
    fn a_cancelled_job_stops_its_work() {
        let mut job = Job::spawn("test", Arc::new(|| {}), |reporter| {
            let mut sent = 0_u64;
            while reporter.send(sent) {
                sent += 1;
                std::thread::sleep(Duration::from_millis(1));
            }
        })
        .unwrap_or_else(|e| panic!("{e}"));
        std::thread::sleep(Duration::from_millis(20));
        job.cancel();
        let news = drain_until_ended(&mut job);
        assert!(job.has_ended(), "the work returned after the cancel");
        assert!(!news.is_empty());
    }
}
