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

use super::presort::{Item, RED};

/// Marks the end of the linked list.
const NIL: u32 = u32::MAX;

/// One rank's list node, with the data a report needs, so that the sweep touches a
/// single array.
#[derive(Debug, Clone, Copy)]
struct Link {
    /// Third coordinate of the item.
    z: f64,
    /// Input id of the item.
    id: u32,
    prev: u32,
    next: u32,
}

/// Reusable linked-list storage, indexed by rank.
#[derive(Debug)]
pub(super) struct SweepList {
    links: Vec<Link>,
}

impl SweepList {
    /// Storage for the ranks of `items`.
    pub(super) fn new(items: &[Item]) -> Self {
        let links = items
            .iter()
            .map(|it| Link {
                z: it.z,
                id: it.id,
                prev: NIL,
                next: NIL,
            })
            .collect();
        Self { links }
    }

    /// Reports every pair (right-half red, left-half blue) of `lo..hi` split at `mid` that
    /// dominates on the last two coordinates. `by_y` and `by_z` are the ranks `lo..hi` in
    /// second- and third-coordinate order (blue before red on equal second coordinate),
    /// tagged with [`RED`] so that the colour needs no look-up.
    pub(super) fn cross(
        &mut self,
        by_y: &[u32],
        by_z: &[u32],
        mid: u32,
        out: &mut Vec<(u32, u32)>,
    ) {
        let links = &mut self.links;
        let mut tail = NIL;
        let mut alive = 0usize;
        for &tag in by_z {
            let r = tag & !RED;
            if tag & RED != 0 && r >= mid {
                links[r as usize].prev = tail;
                links[r as usize].next = NIL;
                if tail != NIL {
                    links[tail as usize].next = r;
                }
                tail = r;
                alive += 1;
            }
        }
        for &tag in by_y {
            if alive == 0 {
                break;
            }
            let r = tag & !RED;
            if tag & RED != 0 {
                if r >= mid {
                    // Unlink r; the sweep has passed its second coordinate.
                    let Link { prev, next, .. } = links[r as usize];
                    if prev != NIL {
                        links[prev as usize].next = next;
                    }
                    if next != NIL {
                        links[next as usize].prev = prev;
                    } else {
                        tail = prev;
                    }
                    alive -= 1;
                }
            } else if r < mid {
                let (z, blue) = (links[r as usize].z, links[r as usize].id);
                let mut c = tail;
                while c != NIL && links[c as usize].z >= z {
                    out.push((links[c as usize].id, blue));
                    c = links[c as usize].prev;
                }
            }
        }
    }
}
