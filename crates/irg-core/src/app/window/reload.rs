//! Hot reload of shaders in a window: a file watcher on the shader folders, and a debounce,
//! because editors save a file in several writes.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use winit::event_loop::EventLoopProxy;

use crate::assets::Assets;

/// How long a burst of file events must be quiet before shaders are rebuilt.
const DEBOUNCE: Duration = Duration::from_millis(150);

/// Files changed on disk, sent into the event loop from the watcher's thread.
#[derive(Debug)]
pub(super) struct FilesChanged(pub(super) Vec<PathBuf>);

/// Collects changed shader files until they have been quiet for [`DEBOUNCE`].
pub(super) struct ShaderWatcher {
    _watcher: notify::RecommendedWatcher,
    pending: Vec<PathBuf>,
    due: Option<Instant>,
}

impl ShaderWatcher {
    /// Watches every shader folder of `assets`; `None` (with a warning) where the system offers
    /// no file watching.
    pub(super) fn new(assets: &Assets, proxy: EventLoopProxy<FilesChanged>) -> Option<Self> {
        use notify::{EventKind, RecursiveMode, Watcher};
        let mut watcher = notify::recommended_watcher(move |res: notify::Result<notify::Event>| {
            if let Ok(event) = res {
                if matches!(event.kind, EventKind::Modify(_) | EventKind::Create(_)) {
                    let _ = proxy.send_event(FilesChanged(event.paths));
                }
            }
        })
        .map_err(|e| log::warn!("shader hot reload disabled: {e}"))
        .ok()?;
        for dir in assets.shader_dirs() {
            if let Err(e) = watcher.watch(&dir, RecursiveMode::Recursive) {
                log::warn!("cannot watch {}: {e}", dir.display());
            }
        }
        Some(ShaderWatcher {
            _watcher: watcher,
            pending: Vec::new(),
            due: None,
        })
    }

    /// Takes files the watcher reported at `now`; the reload waits until they are quiet.
    pub(super) fn changed(&mut self, files: Vec<PathBuf>, now: Instant) {
        self.pending.extend(files);
        self.due = Some(now + DEBOUNCE);
    }

    /// When the loop must wake up to reload, if anything is pending.
    pub(super) fn due(&self) -> Option<Instant> {
        self.due
    }

    /// The files to reload now, once the debounce has passed.
    pub(super) fn take_due(&mut self, now: Instant) -> Option<Vec<PathBuf>> {
        if self.due.is_some_and(|t| t <= now) {
            self.due = None;
            Some(std::mem::take(&mut self.pending))
        } else {
            None
        }
    }
}
