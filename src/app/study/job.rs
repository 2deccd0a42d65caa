//! A study on a thread of its own: the loop of `rayscope study` (reference, then every
//! configuration), sending each result as it is ready, so the UI never waits for it.

use super::Plan;
use crate::Scene;
use crate::study::regions::Regions;
use crate::study::{Measured, Reference, measure, render_reference};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};

/// What the thread sends.
pub(super) enum Update {
    /// The reference (rendered, or the cached one handed back).
    Reference(Reference),
    /// One configuration, measured.
    Measured(Box<Measured>),
    /// Every configuration is measured.
    Finished,
    /// Stopped on request.
    Cancelled,
    /// Stopped by an error.
    Failed(String),
}

/// A running study: its mailbox, its progress counter and its stop flag. Dropping it asks
/// the thread to stop after the render under way (it is not waited for).
pub(super) struct Job {
    pub(super) updates: Receiver<Update>,
    /// The key of the reference this study uses.
    pub(super) reference_key: u64,
    cancel: Arc<AtomicBool>,
    rows_done: Arc<AtomicU64>,
    total_rows: u64,
}

impl Job {
    /// Starts `plan` on `scene` (already at the plan's size), reusing `cached` as the
    /// reference if given; `reference_key` is the reference's [`crate::study::reference_key`].
    pub(super) fn start(
        scene: Scene,
        plan: Plan,
        cached: Option<Reference>,
        reference_key: u64,
    ) -> std::io::Result<Job> {
        let (tx, updates) = channel();
        let cancel = Arc::new(AtomicBool::new(false));
        let rows_done = Arc::new(AtomicU64::new(0));
        let height = u64::from(plan.height);
        let total_rows = height + plan.configurations() as u64 * u64::from(plan.runs.max(1)) * height;
        let (stop, rows) = (cancel.clone(), rows_done.clone());
        std::thread::Builder::new()
            .name("rayscope-study".into())
            .spawn(move || work(&scene, &plan, cached, &stop, &rows, &tx))?;
        Ok(Job { updates, reference_key, cancel, rows_done, total_rows })
    }

    /// Asks the thread to stop after the render under way.
    pub(super) fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Rows rendered over rows to render: 0 to 1.
    pub(super) fn fraction(&self) -> f32 {
        let done = self.rows_done.load(Ordering::Relaxed).min(self.total_rows);
        (done as f64 / self.total_rows.max(1) as f64) as f32
    }
}

impl Drop for Job {
    fn drop(&mut self) {
        self.cancel();
    }
}

/// The study itself. Every send may fail once the panel has gone; the thread then stops.
fn work(
    scene: &Scene,
    plan: &Plan,
    cached: Option<Reference>,
    cancel: &AtomicBool,
    rows: &AtomicU64,
    tx: &Sender<Update>,
) {
    let row_done = || {
        rows.fetch_add(1, Ordering::Relaxed);
    };
    let reference = match cached {
        Some(r) => {
            rows.fetch_add(u64::from(plan.height), Ordering::Relaxed);
            r
        }
        None => match render_reference(scene, plan.reference_spp, &row_done) {
            Ok(r) => r,
            Err(e) => {
                let _ = tx.send(Update::Failed(format!("the reference: {e}")));
                return;
            }
        },
    };
    let regions = Regions::find(scene, &reference.image);
    if tx.send(Update::Reference(reference.clone())).is_err() {
        return;
    }
    for value in &plan.vary.values {
        for &spp in &plan.spp {
            if cancel.load(Ordering::Relaxed) {
                let _ = tx.send(Update::Cancelled);
                return;
            }
            let update = match measure(scene, *value, spp, plan.runs, &reference, &regions, &row_done) {
                Ok(m) => Update::Measured(Box::new(m)),
                Err(e) => Update::Failed(format!("{} at {spp} spp: {e}", value.label())),
            };
            let failed = matches!(update, Update::Failed(_));
            if tx.send(update).is_err() || failed {
                return;
            }
        }
    }
    let _ = tx.send(Update::Finished);
}
