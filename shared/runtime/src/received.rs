//! Slices as a subscriber keeps them: read in place, in the sample's shared memory,
//! while it may borrow more samples of the service; copied out otherwise. The clients
//! keep a job's graph this way, and path-search the node and grasp records it plans on.
use std::cell::Cell;
use std::fmt::{self, Debug};
use std::ops::Deref;
use std::rc::Rc;

use iceoryx2::prelude::ZeroCopySend;
use iceoryx2::sample::Sample;
use pingrip_wire::WireHeader;

use crate::Ipc;

/// The samples of one subscriber held in [`Received`] values, against its limit.
#[derive(Debug)]
pub struct Leases {
    held: Rc<Cell<usize>>,
    limit: usize,
}

impl Leases {
    /// At most `limit` samples kept at once (the service's borrow limit less what a
    /// receive needs).
    pub fn new(limit: usize) -> Self {
        Self {
            held: Rc::new(Cell::new(0)),
            limit,
        }
    }

    /// `sample` kept in place while fewer than the limit are held, else copied (and the
    /// sample released at once).
    pub fn keep<T: ZeroCopySend + Debug + Clone, H: ZeroCopySend + Debug>(
        &self,
        sample: Sample<Ipc, [T], H>,
    ) -> Received<T, H> {
        if self.held.get() >= self.limit {
            return Received(Inner::Owned(sample.payload().to_vec()));
        }
        self.held.set(self.held.get() + 1);
        Received(Inner::Shared {
            sample,
            _lease: Lease(Rc::clone(&self.held)),
        })
    }

    /// Samples held now.
    pub fn held(&self) -> usize {
        self.held.get()
    }
}

/// Returns its sample's lease when dropped.
struct Lease(Rc<Cell<usize>>);

impl Drop for Lease {
    fn drop(&mut self) {
        self.0.set(self.0.get().saturating_sub(1));
    }
}

enum Inner<T: ZeroCopySend + Debug, H: ZeroCopySend + Debug> {
    Shared {
        sample: Sample<Ipc, [T], H>,
        _lease: Lease,
    },
    Owned(Vec<T>),
}

/// A received slice: a `[T]` through `Deref`. Held in shared memory (no copy) unless
/// the client already holds as many samples as the service lets it borrow; `to_vec()`
/// copies it out. Not `Send` (an iceoryx2 sample). Drop it before its subscriber and the
/// cell: a held sample keeps the subscriber's port, and so its node's shared-memory
/// files, alive. `H` is the service's user header.
pub struct Received<T: ZeroCopySend + Debug, H: ZeroCopySend + Debug = WireHeader>(Inner<T, H>);

impl<T: ZeroCopySend + Debug, H: ZeroCopySend + Debug> Received<T, H> {
    /// Whether the slice is read in the sample's shared memory (not copied).
    pub fn is_shared(&self) -> bool {
        matches!(self.0, Inner::Shared { .. })
    }
}

impl<T: ZeroCopySend + Debug, H: ZeroCopySend + Debug> Deref for Received<T, H> {
    type Target = [T];

    fn deref(&self) -> &[T] {
        match &self.0 {
            Inner::Shared { sample, .. } => sample.payload(),
            Inner::Owned(v) => v,
        }
    }
}

impl<T: ZeroCopySend + Debug, H: ZeroCopySend + Debug> From<Vec<T>> for Received<T, H> {
    fn from(v: Vec<T>) -> Self {
        Received(Inner::Owned(v))
    }
}

impl<T: ZeroCopySend + Debug, H: ZeroCopySend + Debug> Default for Received<T, H> {
    fn default() -> Self {
        Vec::new().into()
    }
}

/// A copy (owned, whatever the original is).
impl<T: ZeroCopySend + Debug + Clone, H: ZeroCopySend + Debug> Clone for Received<T, H> {
    fn clone(&self) -> Self {
        self.to_vec().into()
    }
}

impl<T: ZeroCopySend + Debug + PartialEq, H: ZeroCopySend + Debug> PartialEq for Received<T, H> {
    fn eq(&self, other: &Self) -> bool {
        **self == **other
    }
}

impl<T: ZeroCopySend + Debug + PartialEq, H: ZeroCopySend + Debug> PartialEq<[T]>
    for Received<T, H>
{
    fn eq(&self, other: &[T]) -> bool {
        **self == *other
    }
}

impl<T: ZeroCopySend + Debug + PartialEq, H: ZeroCopySend + Debug> PartialEq<&[T]>
    for Received<T, H>
{
    fn eq(&self, other: &&[T]) -> bool {
        **self == **other
    }
}

impl<T: ZeroCopySend + Debug + PartialEq, H: ZeroCopySend + Debug> PartialEq<Vec<T>>
    for Received<T, H>
{
    fn eq(&self, other: &Vec<T>) -> bool {
        **self == **other
    }
}

impl<T: ZeroCopySend + Debug, H: ZeroCopySend + Debug> fmt::Debug for Received<T, H> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Received")
            .field("len", &self.len())
            .field("shared", &self.is_shared())
            .finish()
    }
}
