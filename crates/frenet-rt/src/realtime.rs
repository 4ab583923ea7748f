//! SCHED_FIFO, mlockall and CPU pinning for the loop's thread (Linux), as libfranka does:
//! `--realtime require` refuses to start without them, `try` goes on with what it could get,
//! `off` asks for nothing. The crate's only `unsafe`: three libc calls.
#![allow(unsafe_code)]

/// What was obtained.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RealtimeReport {
    pub fifo: Result<i32, String>,
    pub mlockall: Result<(), String>,
    pub pinned: Result<usize, String>,
}

impl RealtimeReport {
    pub fn all_ok(&self) -> bool {
        self.fifo.is_ok() && self.mlockall.is_ok() && self.pinned.is_ok()
    }

    /// One line per call: what it got or why not.
    pub fn describe(&self) -> String {
        let f = |r: &Result<String, String>| match r {
            Ok(s) => s.clone(),
            Err(e) => format!("not available ({e})"),
        };
        format!(
            "SCHED_FIFO: {}; mlockall: {}; CPU pinning: {}",
            f(&self
                .fifo
                .as_ref()
                .map(|p| format!("priority {p}"))
                .map_err(Clone::clone)),
            f(&self
                .mlockall
                .as_ref()
                .map(|_| "locked".to_string())
                .map_err(Clone::clone)),
            f(&self
                .pinned
                .as_ref()
                .map(|c| format!("CPU {c}"))
                .map_err(Clone::clone)),
        )
    }
}

fn last_os_error() -> String {
    std::io::Error::last_os_error().to_string()
}

/// Asks, for the calling thread, for SCHED_FIFO at `priority`, all memory locked, and the CPU
/// `cpu`. Each call is independent; the report says what worked.
#[cfg(target_os = "linux")]
pub fn enter_realtime(priority: i32, cpu: usize) -> RealtimeReport {
    let param = libc::sched_param {
        sched_priority: priority,
    };
    // SAFETY: `param` is a valid sched_param for the duration of the call; pid 0 is the calling
    // thread; the call reads nothing else.
    let fifo = if unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) } == 0 {
        Ok(priority)
    } else {
        Err(last_os_error())
    };
    // SAFETY: mlockall takes flags only and touches no Rust-visible memory.
    let mlockall = if unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) } == 0 {
        Ok(())
    } else {
        Err(last_os_error())
    };
    // SAFETY: cpu_set_t is plain data, zeroed is its empty set; CPU_SET writes inside it (the
    // index is checked against its capacity first); sched_setaffinity reads `size_of` bytes of
    // it.
    let pinned = unsafe {
        let mut set: libc::cpu_set_t = std::mem::zeroed();
        if cpu >= 8 * std::mem::size_of::<libc::cpu_set_t>() {
            Err(format!("CPU {cpu} out of range"))
        } else {
            libc::CPU_SET(cpu, &mut set);
            if libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set) == 0 {
                Ok(cpu)
            } else {
                Err(last_os_error())
            }
        }
    };
    RealtimeReport {
        fifo,
        mlockall,
        pinned,
    }
}

#[cfg(not(target_os = "linux"))]
pub fn enter_realtime(_priority: i32, _cpu: usize) -> RealtimeReport {
    let no = || Err("not Linux".to_string());
    RealtimeReport {
        fifo: no(),
        mlockall: no(),
        pinned: no(),
    }
}
