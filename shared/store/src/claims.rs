//! Which shard took each chunk of a job's work units: the job's work handed out on
//! demand between grasp-enum instances.
//!
//! A job's units are cut into chunks, each belonging to one shard
//! (`pingrip_planner::WorkPlan::chunks`). A shard takes its own chunks first, in order;
//! one that has none left may take another shard's last free chunk, so a faster instance
//! finishes a slower one's work instead of waiting for it. The file
//! `claims-<count>x<chunks>` holds one byte per chunk: 0 while free, `shard + 1` once
//! taken. Each take locks the file (`flock`), reads it, writes one byte and unlocks, so
//! two instances never take the same chunk. A kill releases the lock, and the bytes stay
//! in the file: a restarted shard redoes exactly the chunks it had taken
//! ([`Claims::mine`]).
use std::fs::{File, OpenOptions};
use std::os::unix::fs::FileExt;
use std::path::PathBuf;

use crate::JobStore;
use crate::error::{StoreError, io};

/// The chunk claims of one job, as seen by one shard.
#[derive(Debug)]
pub struct Claims {
    file: File,
    path: PathBuf,
    shard: u32,
    /// The shard each chunk belongs to.
    owners: Vec<u32>,
}

/// The byte of a chunk taken by `shard`.
fn mark(shard: u32) -> u8 {
    (shard + 1) as u8
}

impl JobStore {
    /// Path of the claims file of `job` split `count` ways into `chunks` chunks.
    pub fn claims_path(&self, job: u64, count: u32, chunks: usize) -> PathBuf {
        self.job_dir(job).join(format!("claims-{count}x{chunks}"))
    }

    /// Opens (creates) the claims of `job` for shard `shard` of `count`; `owners[c]` is
    /// the shard chunk `c` belongs to (the same list for every shard).
    pub fn claims(
        &self,
        job: u64,
        count: u32,
        owners: Vec<u32>,
        shard: u32,
    ) -> Result<Claims, StoreError> {
        let path = self.claims_path(job, count, owners.len());
        if count > 254 || shard >= count || owners.iter().any(|&o| o >= count) {
            return Err(StoreError::Corrupt {
                path,
                message: format!("shard {shard} of {count}: claims take at most 254 shards"),
            });
        }
        let dir = self.job_dir(job);
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(io(&path))?;
        let claims = Claims {
            file,
            path,
            shard,
            owners,
        };
        // The first to open it sizes it; the others find it sized.
        claims.with_lock(|c| {
            let len = c.file.metadata().map_err(io(&c.path))?.len();
            if len != c.owners.len() as u64 {
                if len != 0 {
                    return Err(StoreError::Corrupt {
                        path: c.path.clone(),
                        message: format!("{len} bytes, not one per chunk ({})", c.owners.len()),
                    });
                }
                c.file.set_len(c.owners.len() as u64).map_err(io(&c.path))?;
            }
            Ok(())
        })?;
        Ok(claims)
    }
}

impl Claims {
    /// Runs `f` with the file locked.
    fn with_lock<T>(
        &self,
        f: impl FnOnce(&Self) -> Result<T, StoreError>,
    ) -> Result<T, StoreError> {
        self.file.lock().map_err(io(&self.path))?;
        let result = f(self);
        let unlocked = self.file.unlock().map_err(io(&self.path));
        let value = result?;
        unlocked?;
        Ok(value)
    }

    /// Runs `f` on the chunks' bytes with the file locked (sized by
    /// [`JobStore::claims`]).
    fn locked<T>(
        &self,
        f: impl FnOnce(&Self, &mut [u8]) -> Result<T, StoreError>,
    ) -> Result<T, StoreError> {
        self.with_lock(|c| {
            let mut bytes = vec![0u8; c.owners.len()];
            c.file.read_exact_at(&mut bytes, 0).map_err(io(&c.path))?;
            f(c, &mut bytes)
        })
    }

    /// Marks chunk `c` taken by this shard.
    fn take(&self, bytes: &mut [u8], c: usize) -> Result<(), StoreError> {
        bytes[c] = mark(self.shard);
        self.file
            .write_all_at(&bytes[c..=c], c as u64)
            .map_err(io(&self.path))
    }

    /// The chunks this shard has taken (in an earlier attempt too), in order.
    pub fn mine(&self) -> Result<Vec<usize>, StoreError> {
        self.locked(|c, bytes| {
            Ok((0..bytes.len())
                .filter(|&i| bytes[i] == mark(c.shard))
                .collect())
        })
    }

    /// Takes this shard's first free chunk of its own.
    pub fn take_own(&self) -> Result<Option<usize>, StoreError> {
        self.locked(|c, bytes| {
            let free = (0..bytes.len()).find(|&i| c.owners[i] == c.shard && bytes[i] == 0);
            if let Some(i) = free {
                c.take(bytes, i)?;
            }
            Ok(free)
        })
    }

    /// Takes every free chunk of this shard's own, at once; gives every own chunk this
    /// shard holds now (taken now or before), in order. The others were taken by other
    /// shards.
    pub fn take_all_own(&self) -> Result<Vec<usize>, StoreError> {
        self.locked(|c, bytes| {
            let mut held = Vec::new();
            let mut taken = false;
            for (i, (b, &owner)) in bytes.iter_mut().zip(&c.owners).enumerate() {
                if owner != c.shard {
                    continue;
                }
                if *b == 0 {
                    *b = mark(c.shard);
                    taken = true;
                }
                if *b == mark(c.shard) {
                    held.push(i);
                }
            }
            if taken {
                // One write for them all (a small job's share takes all its chunks here).
                c.file.write_all_at(bytes, 0).map_err(io(&c.path))?;
            }
            Ok(held)
        })
    }

    /// Takes the last free chunk of another shard (the one its owner would reach last).
    pub fn steal(&self) -> Result<Option<usize>, StoreError> {
        self.locked(|c, bytes| {
            let free = (0..bytes.len())
                .rev()
                .find(|&i| c.owners[i] != c.shard && bytes[i] == 0);
            if let Some(i) = free {
                c.take(bytes, i)?;
            }
            Ok(free)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type TestResult = Result<(), Box<dyn std::error::Error>>;

    fn owners() -> Vec<u32> {
        // Shard 0: chunks 0..4, shard 1: chunks 4..7.
        vec![0, 0, 0, 0, 1, 1, 1]
    }

    #[test]
    fn own_chunks_go_first_then_the_others_from_the_end() -> TestResult {
        let dir = tempfile::tempdir()?;
        let store = JobStore::open(dir.path())?;
        let a = store.claims(3, 2, owners(), 0)?;
        let b = store.claims(3, 2, owners(), 1)?;
        assert_eq!(a.take_own()?, Some(0));
        assert_eq!(b.take_own()?, Some(4));
        assert_eq!(b.take_own()?, Some(5));
        assert_eq!(b.take_own()?, Some(6));
        assert_eq!(b.take_own()?, None);
        assert_eq!(b.steal()?, Some(3));
        assert_eq!(a.take_own()?, Some(1));
        assert_eq!(b.steal()?, Some(2));
        assert_eq!(
            a.take_own()?,
            None,
            "the rest of shard 0 was taken by shard 1"
        );
        assert_eq!(a.steal()?, None);
        assert_eq!(b.steal()?, None);
        assert_eq!(a.mine()?, [0, 1]);
        assert_eq!(b.mine()?, [2, 3, 4, 5, 6]);
        // A restarted shard finds its chunks again.
        drop(a);
        assert_eq!(store.claims(3, 2, owners(), 0)?.mine()?, [0, 1]);
        Ok(())
    }

    #[test]
    fn taking_all_own_chunks_leaves_the_stolen_ones() -> TestResult {
        let dir = tempfile::tempdir()?;
        let store = JobStore::open(dir.path())?;
        let a = store.claims(9, 2, owners(), 0)?;
        let b = store.claims(9, 2, owners(), 1)?;
        assert_eq!(a.take_own()?, Some(0));
        assert_eq!(b.steal()?, Some(3));
        assert_eq!(a.take_all_own()?, [0, 1, 2]);
        assert_eq!(b.take_all_own()?, [4, 5, 6]);
        assert_eq!(a.steal()?, None);
        Ok(())
    }

    /// Two handles racing from threads (two open files, as two processes have) take
    /// every chunk exactly once.
    #[test]
    fn racing_shards_take_each_chunk_once() -> TestResult {
        let dir = tempfile::tempdir()?;
        let store = JobStore::open(dir.path())?;
        let owners: Vec<u32> = (0..300).map(|i| (i % 3 == 0) as u32).collect();
        let taken: Vec<Vec<usize>> = std::thread::scope(|s| {
            let handles: Vec<_> = (0..2u32)
                .map(|shard| {
                    let (store, owners) = (&store, owners.clone());
                    s.spawn(move || -> Result<Vec<usize>, StoreError> {
                        let c = store.claims(5, 2, owners, shard)?;
                        let mut got = Vec::new();
                        loop {
                            let next = match c.take_own()? {
                                Some(i) => Some(i),
                                None => c.steal()?,
                            };
                            let Some(i) = next else { break };
                            got.push(i);
                        }
                        Ok(got)
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().expect("claim thread").expect("claims"))
                .collect()
        });
        let mut all: Vec<usize> = taken.concat();
        all.sort_unstable();
        assert_eq!(all, (0..300).collect::<Vec<_>>());
        let mut first = taken[0].clone();
        first.sort_unstable();
        assert_eq!(store.claims(5, 2, owners, 0)?.mine()?, first);
        Ok(())
    }

    #[test]
    fn a_file_of_another_size_is_refused() -> TestResult {
        let dir = tempfile::tempdir()?;
        let store = JobStore::open(dir.path())?;
        let path = store.claims_path(4, 2, 7);
        std::fs::create_dir_all(store.job_dir(4))?;
        std::fs::write(&path, [0u8; 3])?;
        let err = store.claims(4, 2, owners(), 0).err().map(|e| e.to_string());
        assert!(err.is_some_and(|e| e.contains("3 bytes")), "refused");
        Ok(())
    }
}
