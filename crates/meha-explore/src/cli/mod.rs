//! The subcommands of the `meha-explore` binary.

pub mod condition;
pub mod explore;
pub mod merge;
pub mod report;
pub mod response;
pub mod robust;
pub mod simulate;
pub mod size;

use std::io::Write as _;

/// Write to stdout (a closed pipe is not an error worth a panic).
pub fn print(s: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(s.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => Ok(r?),
    }
}
