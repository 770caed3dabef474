//! A value handed from a wgpu callback to the code that waits for it.
//!
//! Natively the callback has run once the device has been polled to
//! completion, so [`Receiver::try_take`] reads it at once; in a browser
//! the callback runs from the page's event loop and the receiver is
//! awaited.

use std::future::Future;
use std::pin::Pin;
use std::sync::{Arc, Mutex};
use std::task::{Context, Poll, Waker};

#[derive(Debug)]
struct Slot<T> {
    value: Option<T>,
    waker: Option<Waker>,
}

/// The callback's end.
#[derive(Debug)]
pub struct Sender<T>(Arc<Mutex<Slot<T>>>);

/// The waiting end: a future of the value.
#[derive(Debug)]
pub struct Receiver<T>(Arc<Mutex<Slot<T>>>);

/// A sender and its receiver.
pub fn channel<T>() -> (Sender<T>, Receiver<T>) {
    let slot = Arc::new(Mutex::new(Slot {
        value: None,
        waker: None,
    }));
    (Sender(slot.clone()), Receiver(slot))
}

impl<T> Sender<T> {
    /// Hands `value` over and wakes the receiver.
    pub fn send(self, value: T) {
        let waker = match self.0.lock() {
            Ok(mut slot) => {
                slot.value = Some(value);
                slot.waker.take()
            }
            Err(_) => None,
        };
        if let Some(waker) = waker {
            waker.wake();
        }
    }
}

impl<T> Receiver<T> {
    /// The value, if it has been sent (natively, where the callback has
    /// run once the device is polled; a browser awaits the receiver).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn try_take(&self) -> Option<T> {
        self.0.lock().ok().and_then(|mut slot| slot.value.take())
    }
}

impl<T> Future for Receiver<T> {
    type Output = T;

    fn poll(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<T> {
        let Ok(mut slot) = self.0.lock() else {
            return Poll::Pending;
        };
        match slot.value.take() {
            Some(value) => Poll::Ready(value),
            None => {
                slot.waker = Some(cx.waker().clone());
                Poll::Pending
            }
        }
    }
}

// Natively: they take the value at once and wait on a thread.
#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn a_sent_value_is_taken_once() {
        let (tx, rx) = channel();
        assert_eq!(rx.try_take(), None::<u32>);
        tx.send(7);
        assert_eq!(rx.try_take(), Some(7));
        assert_eq!(rx.try_take(), None);
    }

    #[test]
    fn the_future_resolves_after_the_send() {
        let (tx, rx) = channel();
        let waiter = std::thread::spawn(move || pollster::block_on(rx));
        tx.send("mapped");
        assert_eq!(waiter.join().unwrap(), "mapped");
    }
}
