//! A render running on a worker thread while the window keeps answering.

use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::sync::mpsc::{self, Receiver};
use std::thread::{Scope, ScopedJoinHandle};

use anyhow::{Result, anyhow};

use super::Setup;
use super::progressive::{self, Update, Watch};
use crate::lesson::Lesson;
use crate::render::{RenderSettings, Renderer};
use crate::scene::Scene;

/// A render running on its worker thread.
pub(super) struct Job<'scope, L> {
    pub(super) setup: Setup<L>,
    pub(super) watch: Arc<Watch>,
    pub(super) updates: Receiver<Update>,
    pub(super) thread: ScopedJoinHandle<'scope, ()>,
}

impl<'scope, L: Lesson> Job<'scope, L> {
    /// Starts rendering `setup` pass by pass ([`progressive::render`]) on a thread of `scope`.
    pub(super) fn start(
        scope: &'scope Scope<'scope, '_>,
        setup: Setup<L>,
        scene: &'scope Scene,
        settings: RenderSettings,
        renderer: &'scope Renderer,
        max_rays: f64,
    ) -> Self {
        let watch = Arc::new(Watch::default());
        let (send, updates) = mpsc::channel();
        let (shared, worker) = (watch.clone(), setup.clone());
        let thread = scope.spawn(move || {
            let scene = worker.scene(scene);
            progressive::render(
                &worker.switches,
                &scene,
                settings,
                renderer,
                max_rays,
                &shared,
                // The window may have closed: the frame is then for no one.
                |update| drop(send.send(update)),
            );
        });
        Job {
            setup,
            watch,
            updates,
            thread,
        }
    }

    /// Gives the render up (within a row) and waits for its thread.
    pub(super) fn give_up(self) -> Result<()> {
        self.watch.cancel.store(true, Ordering::Relaxed);
        self.thread
            .join()
            .map_err(|_| anyhow!("the render thread failed"))
    }
}
