//! Injected failures, for tests only: the failure paths of a real device
//! (loss, a counter past 32 bits) cannot be provoked on demand otherwise.
//!
//! [`FAULT_ENV`] carries one to a binary under test (the end-to-end tests
//! set it; it is deliberately absent from the user-facing help). Values:
//! `lose-device-after-pass=N` destroys the device once pass N (1-based) of
//! a frame has completed; `ray-counter-start=R` starts each frame's ray
//! counter at R instead of 0.

use crate::error::GpuError;

/// The environment variable [`Fault::from_env`] reads.
pub const FAULT_ENV: &str = "RAYGATE_FAULT";

#[doc(hidden)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Fault {
    #[default]
    None,
    /// `Device::destroy` after this many passes of a frame.
    LoseDeviceAfterPass(u32),
    /// The ray counter's value at the start of each frame.
    RayCounterStart(u64),
}

impl Fault {
    /// Parses `lose-device-after-pass=N` or `ray-counter-start=R`.
    pub fn parse(text: &str) -> Result<Fault, GpuError> {
        let bad = || {
            GpuError::BadFault(format!(
                "{FAULT_ENV}={text:?} is not a fault: expected lose-device-after-pass=N \
                 or ray-counter-start=R (a test hook; unset it to render normally)"
            ))
        };
        let (name, value) = text.split_once('=').ok_or_else(bad)?;
        match name.trim() {
            "lose-device-after-pass" => value
                .trim()
                .parse()
                .map(Fault::LoseDeviceAfterPass)
                .map_err(|_| bad()),
            "ray-counter-start" => value
                .trim()
                .parse()
                .map(Fault::RayCounterStart)
                .map_err(|_| bad()),
            _ => Err(bad()),
        }
    }

    /// The fault [`FAULT_ENV`] names, or none when it is unset or empty.
    pub fn from_env() -> Result<Fault, GpuError> {
        match std::env::var(FAULT_ENV) {
            Ok(v) if !v.trim().is_empty() => Fault::parse(&v),
            _ => Ok(Fault::None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faults_parse() {
        assert_eq!(
            Fault::parse("lose-device-after-pass=2").unwrap(),
            Fault::LoseDeviceAfterPass(2)
        );
        assert_eq!(
            Fault::parse("ray-counter-start=4294967000").unwrap(),
            Fault::RayCounterStart(4_294_967_000)
        );
        let e = Fault::parse("explode").unwrap_err().to_string();
        assert!(
            e.contains("RAYGATE_FAULT") && e.contains("lose-device-after-pass"),
            "{e}"
        );
        assert!(Fault::parse("lose-device-after-pass=x").is_err());
    }
}
