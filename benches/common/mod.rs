//! What the benchmarks share: the peak resident memory of a process, from Linux's `/proc`.

/// Peak resident memory (`VmHWM`) of this process, MB; `None` where `/proc` does not tell.
#[allow(dead_code)]
pub fn peak_rss_mb() -> Option<f64> {
    vm_hwm_mb("self")
}

/// Peak resident memory (`VmHWM`) of process `pid` (a number, or `self`), MB; `None` where
/// `/proc` does not tell (another system, or the process has gone).
pub fn vm_hwm_mb(pid: &str) -> Option<f64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}
