//! What every call returns, the thread's last error message, and the one wrapper every entry
//! point runs its body in: a panic is caught there and becomes `FRENET_STATUS_ERR_PANIC`, so
//! none unwinds into C.

use std::cell::RefCell;
use std::ffi::{CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// What a call returns. Zero and positive values are outcomes, negative values errors:
/// after an error, `frenet_last_error()` says what was refused and where.
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrenetStatus {
    /// Done.
    Ok = 0,
    /// `frenet_controller_tick`: the law found its task Jacobian singular; u is its safe
    /// fallback (zero reference velocity) and the caller should stop.
    Singular = 1,
    /// `frenet_controller_tick`: the orthogonal projection failed (since the start or the
    /// last reset); u is the law's at the last good s and the caller should stop.
    ProjectionFailed = 2,
    /// A guard check: a guard tripped; the `FrenetTrip` says which, where and by how much.
    Tripped = 3,
    /// `frenet_udp_robot_read`: no state newer than the last one read has arrived.
    NoState = 4,
    /// The value asked for does not exist (e.g. the gain K of a law without one).
    NoValue = 5,
    /// A pointer that must not be NULL was NULL (or not aligned for its type).
    ErrNull = -1,
    /// An array's length is not the one expected (q, q_dot, tau, u: the joint count n).
    ErrLength = -2,
    /// A value was refused: non-finite, a time not after the previous tick's, an index out of
    /// range, an unknown code, a path or address that is not UTF-8 or not allowed, buffers that
    /// overlap.
    ErrArgument = -3,
    /// The scenario file was refused; the message names the file and the field.
    ErrScenario = -4,
    /// A socket error (the message says which call).
    ErrIo = -5,
    /// A bug in frenet (a panic, caught at the boundary). Destroy the handle; please report the
    /// message.
    ErrPanic = -6,
}

/// A refusal: its status and what to tell the caller.
#[derive(Debug)]
pub(crate) struct Error {
    pub status: FrenetStatus,
    pub message: String,
}

impl Error {
    pub fn new(status: FrenetStatus, message: impl Into<String>) -> Error {
        Error {
            status,
            message: message.into(),
        }
    }

    pub fn argument(message: impl Into<String>) -> Error {
        Error::new(FrenetStatus::ErrArgument, message)
    }
}

thread_local! {
    // Const-initialised: reading it on the success path neither allocates nor initialises.
    static LAST_ERROR: RefCell<Option<CString>> = const { RefCell::new(None) };
}

fn set_last_error(message: String) {
    // An interior NUL (from a file name, say) would cut the message: shown as U+FFFD instead.
    let c = CString::new(message.replace('\0', "\u{FFFD}")).unwrap_or_default();
    LAST_ERROR.with(|e| *e.borrow_mut() = Some(c));
}

/// Runs an entry point's body: its outcome, or its error's status with the message kept for
/// `frenet_last_error` (prefixed by the function's name); a panic is caught and reported as
/// `ErrPanic`. Allocates only on an error.
pub(crate) fn ffi(
    function: &str,
    body: impl FnOnce() -> Result<FrenetStatus, Error>,
) -> FrenetStatus {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(status)) => status,
        Ok(Err(e)) => {
            set_last_error(format!("{function}: {}", e.message));
            e.status
        }
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic".into());
            set_last_error(format!(
                "{function}: internal error (a bug in frenet, please report it): {what}"
            ));
            FrenetStatus::ErrPanic
        }
    }
}

/// The message of the last call on this thread that returned an error (a negative status):
/// what was refused, naming the function, the argument, and for a scenario the file and the
/// field. An empty string when no call has failed on this thread yet. Never NULL.
///
/// The pointer stays valid until the next call on this thread that fails; copy the text to keep
/// it.
#[unsafe(no_mangle)]
pub extern "C" fn frenet_last_error() -> *const c_char {
    static EMPTY: &std::ffi::CStr = c"";
    let p = catch_unwind(|| {
        LAST_ERROR.with(|e| e.borrow().as_ref().map_or(EMPTY.as_ptr(), |c| c.as_ptr()))
    });
    // The CString stays in the thread-local until the next error replaces it.
    p.unwrap_or(EMPTY.as_ptr())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CStr;

    fn last_error() -> String {
        // SAFETY: frenet_last_error never returns NULL; the text lives until the next error on
        // this thread, and is copied here at once.
        unsafe { CStr::from_ptr(frenet_last_error()) }
            .to_str()
            .unwrap()
            .to_string()
    }

    /// A panic in an entry point's body (a bug) comes back as ERR_PANIC (−6, the header's
    /// FRENET_STATUS_ERR_PANIC), with frenet_last_error naming the function and the panic's
    /// message, for both payload types `panic!` makes; it does not unwind out of `ffi`.
    #[test]
    fn a_panic_in_a_body_is_err_panic_and_says_so() {
        let s = ffi("frenet_test_entry", || panic!("index out of range"));
        assert_eq!(s, FrenetStatus::ErrPanic);
        assert_eq!(s as i32, -6);
        assert_eq!(
            last_error(),
            "frenet_test_entry: internal error (a bug in frenet, please report it): index out \
             of range"
        );
        let joint = 8;
        let s = ffi("frenet_other_entry", || panic!("joint {joint} of 7"));
        assert_eq!(s, FrenetStatus::ErrPanic);
        assert!(
            last_error().ends_with("please report it): joint 8 of 7"),
            "{}",
            last_error()
        );
        // A payload that is no string still says it was a panic.
        let s = ffi("frenet_third_entry", || std::panic::panic_any(42_u32));
        assert_eq!(s, FrenetStatus::ErrPanic);
        assert!(
            last_error().ends_with("please report it): a panic"),
            "{}",
            last_error()
        );
    }

    /// The other two outcomes of the wrapper: an error keeps its status and its message; a
    /// success returns its status and leaves the last error as it was.
    #[test]
    fn errors_and_successes_through_the_wrapper() {
        let s = ffi("frenet_test_entry", || {
            Err(Error::new(
                FrenetStatus::ErrLength,
                "q: length 6, expected 7",
            ))
        });
        assert_eq!(s, FrenetStatus::ErrLength);
        assert_eq!(last_error(), "frenet_test_entry: q: length 6, expected 7");
        assert_eq!(
            ffi("frenet_ok", || Ok(FrenetStatus::Tripped)),
            FrenetStatus::Tripped
        );
        assert_eq!(last_error(), "frenet_test_entry: q: length 6, expected 7");
    }

    /// Every `extern "C"` function of the crate runs its body inside `ffi` (or, for the two that
    /// return a pointer, inside its own `catch_unwind`): the test above then covers them all.
    #[test]
    fn every_entry_point_catches_panics() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/src");
        let mut entries = 0;
        for f in std::fs::read_dir(dir).unwrap() {
            let path = f.unwrap().path();
            let text = std::fs::read_to_string(&path).unwrap();
            let mut rest = text.as_str();
            while let Some(i) = rest.find("extern \"C\" fn ") {
                rest = &rest[i + 14..];
                let name: String = rest
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                // The body: from the signature's `{` to the first line that closes it.
                let body = &rest[rest.find('{').unwrap()..];
                let body = &body[..body.find("\n}").unwrap()];
                let first = body.lines().nth(1).unwrap_or("").trim_start();
                let wrapped =
                    first.starts_with(&format!("ffi(\"{name}\"")) || body.contains("catch_unwind(");
                assert!(
                    wrapped,
                    "{}: {name} does not run inside ffi",
                    path.display()
                );
                entries += 1;
            }
        }
        // The ABI's 29 functions of today (frenet.h): a scan that found none would prove nothing.
        assert!(entries >= 29, "{entries} entry points found");
    }
}
