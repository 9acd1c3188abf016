//! The memory a run may use: what the machine (or its cgroup, under a batch scheduler) has
//! available, lowered by `OILSPH_MEMORY_LIMIT` where set (bytes, or with a K, M, G or T
//! suffix in powers of 1024, e.g. `OILSPH_MEMORY_LIMIT=8G` on a shared node).

use sysinfo::{MemoryRefreshKind, RefreshKind, System};

/// The environment variable that caps the memory of a run.
pub const LIMIT_VAR: &str = "OILSPH_MEMORY_LIMIT";

/// Where the limit comes from, for messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// The machine's (or cgroup's) available memory.
    Machine,
    /// `OILSPH_MEMORY_LIMIT`.
    Limit,
}

impl Source {
    /// How a message says it: "free on this machine".
    pub fn words(self) -> &'static str {
        match self {
            Source::Machine => "free on this machine",
            Source::Limit => "allowed by OILSPH_MEMORY_LIMIT",
        }
    }
}

/// The bytes a run may use and where the figure comes from, or `None` where the platform
/// does not tell and no limit is set. An unreadable `OILSPH_MEMORY_LIMIT` is an error:
/// (what is wrong, the fix).
pub fn available() -> Result<Option<(u64, Source)>, (String, String)> {
    let limit = match std::env::var(LIMIT_VAR) {
        Ok(v) => Some(parse_bytes(&v).ok_or_else(|| {
            (
                format!("\"{}\" is not a size", v.escape_debug()),
                format!("give bytes, or a number with K, M, G or T (powers of 1024), e.g. {LIMIT_VAR}=8G, or unset it"),
            )
        })?),
        Err(_) => None,
    };
    let machine = machine_available();
    Ok(match (machine, limit) {
        (Some(m), Some(l)) if m < l => Some((m, Source::Machine)),
        (_, Some(l)) => Some((l, Source::Limit)),
        (Some(m), None) => Some((m, Source::Machine)),
        (None, None) => None,
    })
}

/// Available memory of the machine, lowered to the free part of its cgroup's limit.
fn machine_available() -> Option<u64> {
    let sys = System::new_with_specifics(
        RefreshKind::nothing().with_memory(MemoryRefreshKind::nothing().with_ram()),
    );
    let mut avail = sys.available_memory();
    if let Some(cg) = sys.cgroup_limits() {
        avail = avail.min(cg.free_memory.max(1));
    }
    (avail > 0).then_some(avail)
}

/// `"123"`, `"64M"`, `"8G"`, `"1.5T"` (powers of 1024; a trailing `B` or `iB` allowed).
pub fn parse_bytes(s: &str) -> Option<u64> {
    let t = s.trim();
    let t = t
        .strip_suffix("iB")
        .or_else(|| t.strip_suffix('B'))
        .unwrap_or(t);
    let (num, mult) = match t.chars().last()?.to_ascii_uppercase() {
        'K' => (&t[..t.len() - 1], 1u64 << 10),
        'M' => (&t[..t.len() - 1], 1 << 20),
        'G' => (&t[..t.len() - 1], 1 << 30),
        'T' => (&t[..t.len() - 1], 1 << 40),
        _ => (t, 1),
    };
    let v: f64 = num.trim().parse().ok()?;
    (v.is_finite() && v >= 0.0 && v * (mult as f64) < u64::MAX as f64)
        .then_some((v * mult as f64) as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_in_powers_of_1024() {
        assert_eq!(parse_bytes("123"), Some(123));
        assert_eq!(parse_bytes("64M"), Some(64 << 20));
        assert_eq!(parse_bytes("8G"), Some(8 << 30));
        assert_eq!(parse_bytes("8GiB"), Some(8 << 30));
        assert_eq!(parse_bytes("1.5k"), Some(1536));
        assert_eq!(parse_bytes("lots"), None);
        assert_eq!(parse_bytes("-1G"), None);
        assert_eq!(parse_bytes(""), None);
    }

    #[test]
    fn this_machine_tells_its_memory() {
        // Linux, where CI runs, always does.
        if cfg!(target_os = "linux") {
            assert!(machine_available().is_some_and(|m| m > 1 << 20));
        }
    }
}
