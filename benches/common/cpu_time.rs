//! Criterion's measurement by the bench thread's CPU time
//! (`CLOCK_THREAD_CPUTIME_ID`) instead of the wall clock: on a machine
//! shared with other work, the time the thread waits descheduled no longer
//! counts (what the other work does to the caches still does). The step is
//! single-threaded, so its CPU time is its cost. Values in nanoseconds,
//! formatted as wall times are.

use criterion::measurement::{Measurement, ValueFormatter, WallTime};

/// The bench thread's CPU time.
pub struct ThreadCpuTime;

/// ns, the calling thread's CPU time so far.
fn thread_cpu_ns() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid timespec for the call to write.
    let status = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    assert_eq!(status, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID)");
    t.tv_sec as f64 * 1e9 + t.tv_nsec as f64
}

/// Its formatter: the wall clock's, whose values are nanoseconds too.
static WALL: WallTime = WallTime;

impl Measurement for ThreadCpuTime {
    type Intermediate = f64;
    type Value = f64;

    fn start(&self) -> f64 {
        thread_cpu_ns()
    }

    fn end(&self, start: f64) -> f64 {
        thread_cpu_ns() - start
    }

    fn add(&self, a: &f64, b: &f64) -> f64 {
        a + b
    }

    fn zero(&self) -> f64 {
        0.0
    }

    fn to_f64(&self, value: &f64) -> f64 {
        *value
    }

    fn formatter(&self) -> &dyn ValueFormatter {
        WALL.formatter()
    }
}
