//! What lets a long `tune` survive bad FMUs and interruptions: the tally of
//! failed co-simulations by kind, and checkpoint files of the PSO state.
//!
//! A checkpoint is `HMTUNE01`, a CRC-32 of the rest, then the postcard
//! encoding of [`Checkpoint`] (floats as their bits, so +∞ and every digit
//! survive). It is written after every round to `FILE.tmp`, synced, then
//! renamed over `FILE`: whenever the process dies, even by SIGKILL, `FILE`
//! holds the last completed round.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};

use crate::isolate::FailureKind;
use crate::pso::PsoState;

const MAGIC: &[u8; 8] = b"HMTUNE01";

/// Failed co-simulations of one kind: how many, and the one at the smallest
/// position (so the example does not depend on the order of parallel runs).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct KindTally {
    /// How many.
    pub count: usize,
    /// (position, message) of the smallest failing position.
    pub example: Option<(Vec<f64>, String)>,
}

/// Failed co-simulations by kind.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Failures {
    /// Indexed by `FailureKind::ALL`.
    pub kinds: [KindTally; 4],
}

fn index(kind: FailureKind) -> usize {
    FailureKind::ALL.iter().position(|k| *k == kind).unwrap_or(0)
}

impl Failures {
    /// Counts one failure at `x`.
    pub fn add(&mut self, kind: FailureKind, x: &[f64], message: String) {
        let t = &mut self.kinds[index(kind)];
        t.count += 1;
        let smaller = match &t.example {
            None => true,
            Some((y, _)) => {
                x.iter().zip(y).map(|(a, b)| a.total_cmp(b)).find(|o| o.is_ne()) == Some(std::cmp::Ordering::Less)
            }
        };
        if smaller {
            t.example = Some((x.to_vec(), message));
        }
    }

    /// The tally of one kind.
    pub fn of(&self, kind: FailureKind) -> &KindTally {
        &self.kinds[index(kind)]
    }

    /// All failures.
    pub fn total(&self) -> usize {
        self.kinds.iter().map(|k| k.count).sum()
    }

    /// Count by kind name (every kind, zeros included), for the JSON.
    pub fn counts(&self) -> BTreeMap<String, usize> {
        FailureKind::ALL.iter().map(|k| (k.name().to_string(), self.of(*k).count)).collect()
    }
}

/// What a checkpoint holds: enough to continue a `tune` exactly.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// What the run was (scenario, decision variables, fitness, PSO
    /// options), as (what, text) pairs; a resumed run must match.
    pub setup: Vec<(String, String)>,
    /// Fitness at the scenario's own values.
    pub initial_fitness: f64,
    /// Co-simulations run so far.
    pub co_simulations: usize,
    /// Failures so far.
    pub failures: Failures,
    /// The swarm after the last completed round.
    pub state: PsoState,
}

impl Checkpoint {
    /// Writes atomically: `path.tmp`, synced, then renamed over `path`.
    pub fn write(&self, path: &Path) -> Result<()> {
        let body = postcard::to_stdvec(self).context("cannot encode the checkpoint")?;
        let mut bytes = Vec::with_capacity(body.len() + 12);
        bytes.extend_from_slice(MAGIC);
        bytes.extend_from_slice(&crc32fast::hash(&body).to_le_bytes());
        bytes.extend_from_slice(&body);
        let tmp = temp_path(path);
        let write = || -> std::io::Result<()> {
            let mut f = std::fs::File::create(&tmp)?;
            f.write_all(&bytes)?;
            f.sync_all()?;
            std::fs::rename(&tmp, path)
        };
        write().with_context(|| format!("cannot write the checkpoint {}", path.display()))
    }

    /// Reads a checkpoint, refusing anything that is not one intact.
    pub fn read(path: &Path) -> Result<Checkpoint> {
        let bytes = std::fs::read(path).with_context(|| format!("cannot read the checkpoint {}", path.display()))?;
        if bytes.len() < 12 || &bytes[..8] != MAGIC {
            bail!("{} is not a helmsman tune checkpoint", path.display());
        }
        let crc = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
        if crc32fast::hash(&bytes[12..]) != crc {
            bail!("the checkpoint {} is corrupt (checksum mismatch)", path.display());
        }
        postcard::from_bytes(&bytes[12..])
            .with_context(|| format!("the checkpoint {} cannot be decoded", path.display()))
    }

    /// Refuses to continue under a different setup, naming what differs.
    pub fn check_setup(&self, setup: &[(String, String)], path: &Path) -> Result<()> {
        for ((k, a), (_, b)) in self.setup.iter().zip(setup) {
            if a != b {
                // The first line that differs says enough (a scenario is long).
                let (x, y) = a.lines().zip(b.lines()).find(|(x, y)| x != y).unwrap_or((a.as_str(), b.as_str()));
                bail!(
                    "the checkpoint {} differs from this run in its {k}: resume with the settings of the run that wrote it\n  checkpoint: {}\n  now:        {}",
                    path.display(),
                    x.trim(),
                    y.trim()
                );
            }
        }
        if self.setup.len() != setup.len() {
            bail!("the checkpoint {} was written by another version of helmsman", path.display());
        }
        Ok(())
    }
}

fn temp_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(".tmp");
    path.with_file_name(name)
}
