//! The window's counters, read back without blocking: a copy is recorded
//! only while the buffer is idle, mapped after submit, read when ready.

use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};

use super::readback::{READBACK_BYTES, Timestamps, snapshot};
use super::results::StatsSnapshot;

const IDLE: u8 = 0;
const ENCODED: u8 = 1;
const MAPPING: u8 = 2;
const MAPPED: u8 = 3;
const FAILED: u8 = 4;

/// The window's stats readback buffer and where its map has got to.
#[derive(Debug)]
pub(super) struct AsyncStats {
    buffer: wgpu::Buffer,
    state: Arc<AtomicU8>,
    /// The traced size of the frame whose counters the buffer holds or
    /// will hold.
    copied_from: (u32, u32),
    latest: Option<StatsSnapshot>,
}

impl AsyncStats {
    pub(super) fn new(device: &wgpu::Device) -> AsyncStats {
        AsyncStats {
            buffer: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("stats readback (window)"),
                size: READBACK_BYTES,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            state: Arc::new(AtomicU8::new(IDLE)),
            copied_from: (0, 0),
            latest: None,
        }
    }

    /// The buffer the counters are copied into.
    pub(super) fn buffer(&self) -> &wgpu::Buffer {
        &self.buffer
    }

    /// Whether the buffer is free for the counters of a frame of `traced`
    /// pixels; if so it is taken for them, and the caller records the copy
    /// into [`AsyncStats::buffer`].
    pub(super) fn claim(&mut self, traced: (u32, u32)) -> bool {
        if self.state.load(Ordering::Acquire) != IDLE {
            return false;
        }
        self.state.store(ENCODED, Ordering::Release);
        self.copied_from = traced;
        true
    }

    /// Starts mapping a copy that has been submitted.
    pub(super) fn after_submit(&self) {
        let state = self.state.clone();
        if state.load(Ordering::Acquire) != ENCODED {
            return;
        }
        state.store(MAPPING, Ordering::Release);
        self.buffer.map_async(wgpu::MapMode::Read, .., move |r| {
            state.store(if r.is_ok() { MAPPED } else { FAILED }, Ordering::Release);
        });
    }

    /// The most recent counters that have arrived, reading them out of
    /// the buffer (and freeing it) once its map has resolved; the device
    /// is polled by the caller.
    pub(super) fn poll(&mut self, timestamps: Option<&Timestamps>) -> Option<StatsSnapshot> {
        let state = self.state.load(Ordering::Acquire);
        if state == MAPPED {
            let snapshot = self
                .buffer
                .get_mapped_range(..)
                .ok()
                .map(|view| snapshot(&view, timestamps, self.copied_from));
            self.buffer.unmap();
            if snapshot.is_some() {
                self.latest = snapshot;
            }
            self.state.store(IDLE, Ordering::Release);
        } else if state == FAILED {
            self.state.store(IDLE, Ordering::Release);
        }
        self.latest
    }
}
