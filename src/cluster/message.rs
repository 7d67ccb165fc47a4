//! The messages of the protocol and their bytes: a tag byte, then for a
//! task its index (u64, little-endian), for a finished task its index, 1
//! for a result or 0 for an error, and the result's bytes or the error's
//! text.

/// From rank 0 to a worker rank.
#[derive(Debug, Clone, PartialEq)]
pub enum ToWorker {
    /// A phase starts: what its tasks are made from.
    Phase(Vec<u8>),
    /// Compute the task of this index.
    Task(u64),
    /// No more tasks this phase.
    Done,
    /// The job is over.
    Quit,
}

/// A task a worker has finished: its index, and its bytes or why it
/// failed.
#[derive(Debug, Clone, PartialEq)]
pub struct Finished {
    /// The task's index.
    pub index: u64,
    /// What it gave.
    pub outcome: Result<Vec<u8>, String>,
}

/// From a worker rank to rank 0.
#[derive(Debug, Clone, PartialEq)]
pub enum ToRoot {
    /// A thread is free: a task, please (with the task it just finished).
    Ask(Option<Finished>),
    /// A task finished after the worker was told `Done`.
    Hand(Finished),
}

/// Why a message could not be read: a rank of another build, or a bug.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("a message of {len} bytes with tag {tag} is not one of this dmp's")]
pub struct Garbled {
    tag: u8,
    len: usize,
}

impl ToWorker {
    /// Its bytes.
    pub fn encode(&self) -> Vec<u8> {
        match self {
            ToWorker::Phase(ctx) => [&[1u8][..], ctx].concat(),
            ToWorker::Task(i) => [&[2u8][..], &i.to_le_bytes()].concat(),
            ToWorker::Done => vec![3],
            ToWorker::Quit => vec![4],
        }
    }

    /// From its bytes.
    pub fn decode(b: &[u8]) -> Result<ToWorker, Garbled> {
        let garbled = Garbled {
            tag: b.first().copied().unwrap_or(0),
            len: b.len(),
        };
        match (b.first(), b.len()) {
            (Some(1), _) => Ok(ToWorker::Phase(b[1..].to_vec())),
            (Some(2), 9) => Ok(ToWorker::Task(index(&b[1..9]))),
            (Some(3), 1) => Ok(ToWorker::Done),
            (Some(4), 1) => Ok(ToWorker::Quit),
            _ => Err(garbled),
        }
    }
}

fn index(b: &[u8]) -> u64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[..8]);
    u64::from_le_bytes(a)
}

impl Finished {
    fn encode_into(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.index.to_le_bytes());
        match &self.outcome {
            Ok(bytes) => {
                out.push(1);
                out.extend_from_slice(bytes);
            }
            Err(why) => {
                out.push(0);
                out.extend_from_slice(why.as_bytes());
            }
        }
    }

    fn decode(b: &[u8]) -> Option<Finished> {
        if b.len() < 9 {
            return None;
        }
        let outcome = match b[8] {
            1 => Ok(b[9..].to_vec()),
            0 => Err(String::from_utf8_lossy(&b[9..]).into_owned()),
            _ => return None,
        };
        Some(Finished {
            index: index(&b[..8]),
            outcome,
        })
    }
}

impl ToRoot {
    /// Its bytes.
    pub fn encode(&self) -> Vec<u8> {
        let mut out = Vec::new();
        match self {
            ToRoot::Ask(None) => out.push(10),
            ToRoot::Ask(Some(f)) => {
                out.push(11);
                f.encode_into(&mut out);
            }
            ToRoot::Hand(f) => {
                out.push(12);
                f.encode_into(&mut out);
            }
        }
        out
    }

    /// From its bytes.
    pub fn decode(b: &[u8]) -> Result<ToRoot, Garbled> {
        let garbled = Garbled {
            tag: b.first().copied().unwrap_or(0),
            len: b.len(),
        };
        match b.first() {
            Some(10) if b.len() == 1 => Ok(ToRoot::Ask(None)),
            Some(11) => Finished::decode(&b[1..])
                .map(|f| ToRoot::Ask(Some(f)))
                .ok_or(garbled),
            Some(12) => Finished::decode(&b[1..]).map(ToRoot::Hand).ok_or(garbled),
            _ => Err(garbled),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_message_reads_back_as_it_was_sent() {
        for m in [
            ToWorker::Phase(b"{\"net\":1}".to_vec()),
            ToWorker::Phase(vec![]),
            ToWorker::Task(u64::MAX - 3),
            ToWorker::Done,
            ToWorker::Quit,
        ] {
            assert_eq!(ToWorker::decode(&m.encode()), Ok(m));
        }
        let ok = Finished {
            index: 7,
            outcome: Ok(vec![0, 1, 2, 255]),
        };
        let err = Finished {
            index: 1 << 40,
            outcome: Err("run 3: it blew up".into()),
        };
        for m in [
            ToRoot::Ask(None),
            ToRoot::Ask(Some(ok.clone())),
            ToRoot::Hand(err),
            ToRoot::Hand(ok),
        ] {
            assert_eq!(ToRoot::decode(&m.encode()), Ok(m));
        }
    }

    #[test]
    fn a_foreign_message_is_refused_not_misread() {
        assert!(ToWorker::decode(&[2, 1, 2]).is_err());
        assert!(ToWorker::decode(&[]).is_err());
        assert!(ToRoot::decode(&[11, 1]).is_err());
        assert!(ToRoot::decode(&[99]).is_err());
    }
}
