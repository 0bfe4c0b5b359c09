//! Handles of frames and points: indices into a [`World`](super::World).

/// A reference frame: an index into a [`World`](super::World).
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct FrameId(pub(crate) u32);

/// A point: an index into a [`World`](super::World).
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct PointId(pub(crate) u32);

impl FrameId {
    pub(crate) fn index(self) -> usize {
        self.0 as usize
    }
}

impl PointId {
    pub(crate) fn index(self) -> usize {
        self.0 as usize
    }
}
