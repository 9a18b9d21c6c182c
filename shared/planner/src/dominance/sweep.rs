//! The 2-D merge step: pairs that straddle one split of the first coordinate.
//!
//! Inside a rank range `lo..hi` split at `mid`, every red item of the right half has a
//! first coordinate `>=` every blue item of the left half (see [`super::presort`]), so a
//! straddling pair only has to be checked on the last two coordinates. The sweep visits
//! the range in increasing second coordinate while the right-half reds still "alive"
//! (second coordinate `>=` the sweep's) sit in a doubly linked list sorted by third
//! coordinate. A red leaves the list when the sweep passes it; a blue reports the tail of
//! the list from the largest third coordinate down to its own, so it costs one step more
//! than its output. With both orders presorted the step is linear plus output.

use super::presort::Item;

/// Marks the end of the linked list.
pub(super) const NIL: u32 = u32::MAX;

/// Reusable linked-list storage, indexed by rank.
#[derive(Debug)]
pub(super) struct SweepList {
    prev: Vec<u32>,
    next: Vec<u32>,
}

impl SweepList {
    /// Storage for ranks `0..len`.
    pub(super) fn new(len: usize) -> Self {
        Self {
            prev: vec![NIL; len],
            next: vec![NIL; len],
        }
    }

    /// Reports every pair (right-half red, left-half blue) of `lo..hi` split at `mid` that
    /// dominates on the last two coordinates. `by_y` and `by_z` are the ranks `lo..hi` in
    /// second- and third-coordinate order (blue before red on equal second coordinate).
    pub(super) fn cross(
        &mut self,
        items: &[Item],
        by_y: &[u32],
        by_z: &[u32],
        mid: u32,
        out: &mut Vec<(u32, u32)>,
    ) {
        let mut tail = NIL;
        let mut alive = 0usize;
        for &r in by_z {
            if r >= mid && items[r as usize].red {
                self.prev[r as usize] = tail;
                self.next[r as usize] = NIL;
                if tail != NIL {
                    self.next[tail as usize] = r;
                }
                tail = r;
                alive += 1;
            }
        }
        for &r in by_y {
            if alive == 0 {
                break;
            }
            let item = &items[r as usize];
            if r >= mid {
                if item.red {
                    tail = self.unlink(r, tail);
                    alive -= 1;
                }
            } else if !item.red {
                let mut c = tail;
                while c != NIL && items[c as usize].z >= item.z {
                    out.push((items[c as usize].id, item.id));
                    c = self.prev[c as usize];
                }
            }
        }
    }

    /// Removes `r` from the list and returns the new tail.
    fn unlink(&mut self, r: u32, tail: u32) -> u32 {
        let (p, n) = (self.prev[r as usize], self.next[r as usize]);
        if p != NIL {
            self.next[p as usize] = n;
        }
        if n != NIL {
            self.prev[n as usize] = p;
            tail
        } else {
            p
        }
    }
}
