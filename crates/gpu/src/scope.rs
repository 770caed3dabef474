//! Error scopes around GPU work, for every renderer on a device: the one
//! place that turns a validation or out-of-memory error into a value.
//!
//! Natively a scope's result is ready as soon as it is popped. In a
//! browser it is a promise that resolves only after the page returns to
//! its event loop, which a frame cannot wait for; there the work runs
//! unscoped, and an error reaches the device's uncaptured-error handler
//! instead ([`crate::GpuContext::take_uncaptured_errors`]), which the web
//! front end checks every frame.

/// Out-of-memory and validation error scopes pushed on a device, popped
/// together by [`ErrorScopes::pop`].
#[derive(Debug)]
pub struct ErrorScopes {
    #[cfg(not(target_arch = "wasm32"))]
    pushed: (wgpu::ErrorScopeGuard, wgpu::ErrorScopeGuard),
}

impl ErrorScopes {
    /// Pushes both scopes on `device`.
    pub fn push(device: &wgpu::Device) -> ErrorScopes {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
            let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
            ErrorScopes {
                pushed: (oom, validation),
            }
        }
        #[cfg(target_arch = "wasm32")]
        {
            let _ = device;
            ErrorScopes {}
        }
    }

    /// Pops both scopes (the inner first) and returns the first error
    /// either caught.
    pub fn pop(self) -> Option<wgpu::Error> {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let (oom, validation) = self.pushed;
            let v = pollster::block_on(validation.pop());
            let o = pollster::block_on(oom.pop());
            v.or(o)
        }
        #[cfg(target_arch = "wasm32")]
        None
    }
}

/// Runs `f` inside [`ErrorScopes`] on `device` and returns its result with
/// the first error caught, if any.
pub fn scoped<T>(device: &wgpu::Device, f: impl FnOnce() -> T) -> (T, Option<wgpu::Error>) {
    let scopes = ErrorScopes::push(device);
    let result = f();
    (result, scopes.pop())
}

/// [`scoped`] around a future, for the browser: there a scope's result is
/// a promise, which work that awaits anyway (an offscreen frame's
/// readbacks) can await too, so such work runs inside real scopes.
#[cfg(target_arch = "wasm32")]
pub async fn scoped_async<T>(
    device: &wgpu::Device,
    f: impl std::future::Future<Output = T>,
) -> (T, Option<wgpu::Error>) {
    let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let result = f.await;
    let v = validation.pop().await;
    let o = oom.pop().await;
    (result, v.or(o))
}
