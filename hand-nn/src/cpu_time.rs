//! CPU time of the calling thread, to compare training times on a machine
//! shared with other work (wall-clock time then mostly measures the load).

/// Seconds of CPU time the calling thread has used so far: the first field
/// (nanoseconds on the CPU) of Linux's `/proc/thread-self/schedstat`;
/// `None` where that file does not exist or cannot be parsed. Only
/// differences between two calls on the same thread are meaningful.
pub fn thread_cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: u64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns as f64 * 1e-9)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cpu_time_grows_with_work_on_linux() {
        let Some(t0) = thread_cpu_seconds() else {
            return;
        };
        let mut x = 0.0f64;
        for i in 0..20_000_000u64 {
            x += (i as f64).sqrt();
        }
        let t1 = thread_cpu_seconds().unwrap();
        assert!(x > 0.0 && t1 > t0, "{t0} → {t1}");
    }
}
