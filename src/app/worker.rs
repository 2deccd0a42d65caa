//! Progressive rendering on a background thread: a coarse pass first, then finer ones, so
//! the UI shows something at once and never waits for a render.

use crate::render::try_render_with;
use crate::tracer::NoObserver;
use crate::{Image, Scene};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The divisors of the image size, coarse to full.
pub const PASSES: [u32; 4] = [8, 4, 2, 1];

/// One finished pass.
pub struct Pass {
    /// Which scene version it renders.
    pub version: u64,
    /// The divisor of the image size (1: full resolution).
    pub divisor: u32,
    /// The image, `width / divisor` by `height / divisor`.
    pub image: Image,
    /// How long the pass took.
    pub elapsed: Duration,
}

struct Job {
    version: u64,
    scene: Arc<Scene>,
}

/// The render thread and its mailboxes.
pub struct RenderWorker {
    jobs: Option<Sender<Job>>,
    passes: Receiver<Pass>,
    latest: Arc<AtomicU64>,
    thread: Option<JoinHandle<()>>,
}

impl RenderWorker {
    /// Starts the thread; `wake` is called after each pass (to repaint the UI).
    pub fn start(wake: impl Fn() + Send + 'static) -> RenderWorker {
        let (jobs, job_rx) = channel::<Job>();
        let (pass_tx, passes) = channel();
        let latest = Arc::new(AtomicU64::new(0));
        let seen = latest.clone();
        let thread = std::thread::Builder::new()
            .name("rayscope-render".into())
            .spawn(move || {
                while let Ok(mut job) = job_rx.recv() {
                    // Only the newest request matters.
                    while let Ok(newer) = job_rx.try_recv() {
                        job = newer;
                    }
                    for divisor in PASSES {
                        if seen.load(Ordering::Relaxed) != job.version {
                            break; // a newer scene is waiting
                        }
                        let (w, h) = (job.scene.camera.width, job.scene.camera.height);
                        let (pw, ph) = ((w / divisor).max(1), (h / divisor).max(1));
                        if divisor > 1 && (pw == w || ph == h) {
                            continue;
                        }
                        let scene = job.scene.as_ref().clone().with_image_size(pw, ph);
                        let start = Instant::now();
                        // An image too large for memory is skipped, never an abort; the
                        // app's size limits make that rare.
                        let Ok(rendered) = try_render_with(&scene, || NoObserver, &|| {}) else { break };
                        let image = rendered.image;
                        let pass = Pass { version: job.version, divisor, image, elapsed: start.elapsed() };
                        if pass_tx.send(pass).is_err() {
                            return;
                        }
                        wake();
                    }
                }
            })
            .ok();
        RenderWorker { jobs: Some(jobs), passes, latest, thread }
    }

    /// Asks for `scene` (version `version`) to be rendered, abandoning older requests.
    pub fn request(&self, version: u64, scene: Arc<Scene>) {
        self.latest.store(version, Ordering::Relaxed);
        if let Some(jobs) = &self.jobs {
            let _ = jobs.send(Job { version, scene });
        }
    }

    /// Passes finished since the last call.
    pub fn finished(&self) -> Vec<Pass> {
        self.passes.try_iter().collect()
    }
}

impl Drop for RenderWorker {
    fn drop(&mut self) {
        self.latest.store(u64::MAX, Ordering::Relaxed);
        self.jobs.take(); // closes the channel: the thread ends after its current pass
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
