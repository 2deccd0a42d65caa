//! Ray counts, kept by the tracer for the benchmark.

use std::ops::AddAssign;

/// How many rays of each kind were traced.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RayStats {
    /// Primary rays.
    pub primary: u64,
    /// Shadow rays.
    pub shadow: u64,
    /// Reflected and refracted rays.
    pub secondary: u64,
}

impl RayStats {
    /// All rays.
    #[must_use]
    pub fn total(&self) -> u64 {
        self.primary + self.shadow + self.secondary
    }
}

impl AddAssign for RayStats {
    fn add_assign(&mut self, other: RayStats) {
        self.primary += other.primary;
        self.shadow += other.shadow;
        self.secondary += other.secondary;
    }
}
