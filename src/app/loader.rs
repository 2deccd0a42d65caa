//! Reading scenes on a thread of their own, so that the window stays live (the last scene
//! still picked, stepped and rendered) while a large mesh is read and its structure built.
//! The newest request wins: starting a load drops the one in progress.

use super::scenes::SceneSource;
use super::state::LoadedScene;
use std::sync::mpsc::{Receiver, RecvTimeoutError, TryRecvError, channel};
use std::time::{Duration, Instant};

/// A load in progress, as the toolbar shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct Loading {
    /// What is being read.
    pub source: SceneSource,
    /// For how long so far.
    pub elapsed: Duration,
}

/// A finished load and how long it took.
pub(super) struct Finished {
    pub scene: LoadedScene,
    pub took: Duration,
}

struct Pending {
    source: SceneSource,
    reset_settings: bool,
    started: Instant,
    result: Receiver<Result<crate::Scene, String>>,
}

/// At most one scene being read.
#[derive(Default)]
pub(super) struct SceneLoader {
    pending: Option<Pending>,
}

impl SceneLoader {
    /// Starts reading `source`; a load still in progress is dropped (its thread runs to its
    /// end and its scene is thrown away). `wake` is called from the thread when the scene
    /// is ready. If no thread can be started the scene is read here, before this returns.
    pub fn start(&mut self, source: SceneSource, reset_settings: bool, wake: impl Fn() + Send + 'static) {
        let (tx, rx) = channel();
        let job = source.clone();
        let spawned = std::thread::Builder::new().name("rayscope-load".into()).spawn({
            let tx = tx.clone();
            move || {
                // The receiver is gone if a newer load replaced this one: nothing to do.
                if tx.send(job.load()).is_ok() {
                    wake();
                }
            }
        });
        if spawned.is_err() {
            let _ = tx.send(source.load());
        }
        self.pending = Some(Pending { source, reset_settings, started: Instant::now(), result: rx });
    }

    /// The load in progress, if any: what and for how long.
    pub fn loading(&self) -> Option<Loading> {
        self.pending.as_ref().map(|p| Loading { source: p.source.clone(), elapsed: p.started.elapsed() })
    }

    /// What the load in progress reads and whether it resets the settings.
    pub fn pending(&self) -> Option<(&SceneSource, bool)> {
        self.pending.as_ref().map(|p| (&p.source, p.reset_settings))
    }

    /// Drops the load in progress; `true` if there was one.
    pub fn cancel(&mut self) -> bool {
        self.pending.take().is_some()
    }

    /// The finished load, if it has finished (without waiting).
    pub fn poll(&mut self) -> Option<Finished> {
        let p = self.pending.as_ref()?;
        let result = match p.result.try_recv() {
            Ok(result) => result,
            Err(TryRecvError::Empty) => return None,
            Err(TryRecvError::Disconnected) => Err(Self::stopped(&p.source)),
        };
        self.finish(result)
    }

    /// The finished load, waiting up to `wait` for it.
    pub fn wait(&mut self, wait: Duration) -> Option<Finished> {
        let p = self.pending.as_ref()?;
        let result = match p.result.recv_timeout(wait) {
            Ok(result) => result,
            Err(RecvTimeoutError::Timeout) => return None,
            Err(RecvTimeoutError::Disconnected) => Err(Self::stopped(&p.source)),
        };
        self.finish(result)
    }

    fn finish(&mut self, result: Result<crate::Scene, String>) -> Option<Finished> {
        let p = self.pending.take()?;
        let scene = LoadedScene { source: p.source, reset_settings: p.reset_settings, result };
        Some(Finished { scene, took: p.started.elapsed() })
    }

    /// The error for a thread that ended without a result.
    fn stopped(source: &SceneSource) -> String {
        format!(
            "{}: reading the scene stopped before it finished (a fault of rayscope's own)",
            source.label()
        )
    }
}
