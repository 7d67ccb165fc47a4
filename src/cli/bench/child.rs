//! A timed engine run as a child process: optionally pinned to one core,
//! its output collected, and its peak resident set read when it is reaped
//! (`wait4`'s `ru_maxrss`), so that each engine's memory is its own.

use std::io::Read;
use std::process::{Command, Stdio};

/// A child that has ended.
#[derive(Debug)]
pub struct Finished {
    /// Its standard output.
    pub stdout: String,
    /// Its standard error.
    pub stderr: String,
    /// Exited with code 0.
    pub ok: bool,
    /// How it ended, for a message: `exit code N` or `signal N`.
    pub status: String,
    /// Its peak resident set, bytes: every page of the process that was in
    /// memory at once at the worst moment (the executable and its shared
    /// libraries as far as they were touched, the heap, the stacks).
    pub max_rss_bytes: u64,
}

/// The CPUs this process may run on.
pub fn allowed_cpus() -> Vec<usize> {
    // SAFETY: `set` is a plain bit set that sched_getaffinity fills; its size
    // is passed with it.
    unsafe {
        let mut set: libc::cpu_set_t = std::mem::zeroed();
        if libc::sched_getaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &mut set) != 0 {
            return Vec::new();
        }
        (0..libc::CPU_SETSIZE as usize)
            .filter(|&c| libc::CPU_ISSET(c, &set))
            .collect()
    }
}

/// Run `cmd` to its end, on CPU `pin` alone if given; its standard input is
/// empty.
pub fn run(mut cmd: Command, pin: Option<usize>) -> std::io::Result<Finished> {
    use std::os::unix::process::CommandExt;
    cmd.stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    if let Some(cpu) = pin {
        if cpu >= libc::CPU_SETSIZE as usize {
            return Err(std::io::Error::other(format!("there is no CPU {cpu}")));
        }
        // SAFETY: between fork and exec the closure only fills a bit set on
        // the stack and makes one system call; it allocates nothing and
        // takes no lock.
        unsafe {
            cmd.pre_exec(move || {
                let mut set: libc::cpu_set_t = std::mem::zeroed();
                libc::CPU_SET(cpu, &mut set);
                if libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
    }
    let mut child = cmd.spawn()?;
    let (Some(mut out), Some(mut err)) = (child.stdout.take(), child.stderr.take()) else {
        return Err(std::io::Error::other(
            "the child's output pipes are missing",
        ));
    };
    // Both pipes are drained at once, so that a child filling one while we
    // wait on the other cannot block.
    let errors = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = err.read_to_end(&mut s);
        s
    });
    let mut stdout = Vec::new();
    out.read_to_end(&mut stdout)?;
    let stderr = errors.join().unwrap_or_default();
    let pid = child.id() as libc::pid_t;
    let mut status: libc::c_int = 0;
    // SAFETY: `usage` is plain data that wait4 fills; the pid is our child's
    // and is reaped here, once (std's `Child` is not waited on after this).
    let usage = unsafe {
        let mut usage: libc::rusage = std::mem::zeroed();
        loop {
            if libc::wait4(pid, &mut status, 0, &mut usage) == pid {
                break usage;
            }
            let e = std::io::Error::last_os_error();
            if e.kind() != std::io::ErrorKind::Interrupted {
                return Err(e);
            }
        }
    };
    let (ok, how) = if libc::WIFEXITED(status) {
        let code = libc::WEXITSTATUS(status);
        (code == 0, format!("exit code {code}"))
    } else if libc::WIFSIGNALED(status) {
        (false, format!("signal {}", libc::WTERMSIG(status)))
    } else {
        (false, format!("status {status}"))
    };
    Ok(Finished {
        stdout: String::from_utf8_lossy(&stdout).into_owned(),
        stderr: String::from_utf8_lossy(&stderr).into_owned(),
        ok,
        status: how,
        // Linux gives ru_maxrss in KiB.
        max_rss_bytes: (usage.ru_maxrss.max(0) as u64) * 1024,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pinned child runs on that CPU alone, and its peak resident set
    /// grows with what it touches.
    #[test]
    fn pins_the_child_and_reads_its_peak_memory() {
        let cpus = allowed_cpus();
        assert!(!cpus.is_empty());
        let cpu = *cpus.last().unwrap_or(&0);
        let mut c = Command::new("sh");
        c.args(["-c", "grep Cpus_allowed_list /proc/self/status"]);
        let f = run(c, Some(cpu)).expect("sh runs");
        assert!(f.ok, "{}", f.status);
        assert_eq!(
            f.stdout.split_whitespace().last(),
            Some(cpu.to_string().as_str()),
            "{}",
            f.stdout
        );
        let small = run(Command::new("true"), None).expect("true runs");
        // 64 MB written by a child: its peak is above that, the small one's far below.
        let mut c = Command::new("sh");
        c.args([
            "-c",
            "x=$(head -c 67108864 /dev/zero | tr '\\0' x); echo ${#x}",
        ]);
        let big = run(c, None).expect("sh runs");
        assert!(big.ok, "{} {}", big.status, big.stderr);
        assert!(big.max_rss_bytes > 64 << 20, "{}", big.max_rss_bytes);
        assert!(small.max_rss_bytes < 32 << 20, "{}", small.max_rss_bytes);
        let failed = run(Command::new("false"), None).expect("false runs");
        assert!(!failed.ok);
        assert_eq!(failed.status, "exit code 1");
    }
}
