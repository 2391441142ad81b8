//! Optional real-time measures: SCHED_FIFO, locked memory, CPU pinning. Each one that the system
//! refuses (no CAP_SYS_NICE, an rlimit, a container) becomes a warning, never a failure.

use serde::{Deserialize, Serialize};

/// What to ask for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RealtimeOptions {
    /// SCHED_FIFO priority (1-99) for the loop thread.
    pub fifo_priority: Option<i32>,
    /// mlockall(MCL_CURRENT | MCL_FUTURE): no page faults in the loop.
    pub lock_memory: bool,
    /// Pin the loop thread to this CPU.
    pub cpu: Option<usize>,
}

impl RealtimeOptions {
    /// Checks the values before anything is applied: a priority SCHED_FIFO has, a CPU this
    /// machine has (CPU_SET would write outside its set for a larger number).
    pub fn check(&self) -> Result<(), crate::HilError> {
        if let Some(p) = self.fifo_priority {
            if !(1..=99).contains(&p) {
                return Err(crate::HilError::Config(format!("fifo_priority = {p} is out of range: allowed 1 ..= 99")));
            }
        }
        if let Some(cpu) = self.cpu {
            // SAFETY: sysconf takes a constant name and returns a count (or -1).
            let configured = unsafe { libc::sysconf(libc::_SC_NPROCESSORS_CONF) }.max(1) as usize;
            let limit = configured.min(libc::CPU_SETSIZE as usize);
            if cpu >= limit {
                return Err(crate::HilError::Config(format!(
                    "cpu = {cpu} is out of range: allowed 0 ..= {} (this machine's CPUs)",
                    limit - 1
                )));
            }
        }
        Ok(())
    }
}

/// What the kernel counted for the calling thread so far: what can stretch a period besides
/// the work itself.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ThreadUsage {
    /// Page faults served without I/O, and with I/O.
    pub minor_faults: u64,
    pub major_faults: u64,
    /// Context switches: the thread waited (sleep, I/O), or was preempted.
    pub voluntary_switches: u64,
    pub involuntary_switches: u64,
}

impl ThreadUsage {
    /// The calling thread's counters (zeros where the kernel refuses).
    pub fn now() -> ThreadUsage {
        // SAFETY: a zeroed rusage is valid to write to; RUSAGE_THREAD is the calling thread.
        let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
        if unsafe { libc::getrusage(libc::RUSAGE_THREAD, &mut usage) } != 0 {
            return ThreadUsage::default();
        }
        ThreadUsage {
            minor_faults: usage.ru_minflt as u64,
            major_faults: usage.ru_majflt as u64,
            voluntary_switches: usage.ru_nvcsw as u64,
            involuntary_switches: usage.ru_nivcsw as u64,
        }
    }

    /// Counts since `earlier`.
    pub fn since(&self, earlier: &ThreadUsage) -> ThreadUsage {
        ThreadUsage {
            minor_faults: self.minor_faults.saturating_sub(earlier.minor_faults),
            major_faults: self.major_faults.saturating_sub(earlier.major_faults),
            voluntary_switches: self.voluntary_switches.saturating_sub(earlier.voluntary_switches),
            involuntary_switches: self.involuntary_switches.saturating_sub(earlier.involuntary_switches),
        }
    }
}

/// Whether the kernel throttles real-time threads (`kernel.sched_rt_runtime_us` not -1): a
/// SCHED_FIFO thread that never sleeps is then stopped for the rest of each throttling period.
pub fn rt_throttling() -> Option<i64> {
    let text = std::fs::read_to_string("/proc/sys/kernel/sched_rt_runtime_us").ok()?;
    text.trim().parse::<i64>().ok().filter(|&v| v >= 0)
}

/// Applies the measures to the calling thread; returns one warning per measure refused. The
/// options must have passed [`RealtimeOptions::check`].
pub fn apply(options: &RealtimeOptions) -> Vec<String> {
    let mut warnings = Vec::new();
    let errno = || std::io::Error::last_os_error();
    if let Some(priority) = options.fifo_priority {
        let param = libc::sched_param { sched_priority: priority };
        // SAFETY: plain syscall on the calling thread (pid 0) with a valid parameter struct.
        if unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) } != 0 {
            warnings.push(format!(
                "SCHED_FIFO priority {priority} refused ({}); running with normal scheduling, expect jitter",
                errno()
            ));
        }
    }
    if options.lock_memory {
        // SAFETY: mlockall takes flags only.
        if unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) } != 0 {
            warnings.push(format!("mlockall refused ({}); memory may be paged out during the run", errno()));
        }
    }
    if let Some(cpu) = options.cpu {
        // SAFETY: a zeroed cpu_set_t is a valid empty set; CPU_SET writes inside it.
        let ok = unsafe {
            let mut set: libc::cpu_set_t = std::mem::zeroed();
            libc::CPU_SET(cpu, &mut set);
            libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set) == 0
        };
        if !ok {
            warnings.push(format!("pinning to CPU {cpu} refused ({}); the thread may migrate", errno()));
        }
    }
    warnings
}
