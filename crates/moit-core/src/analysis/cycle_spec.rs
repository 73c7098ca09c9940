//! Where a model's limit cycle lives: the section its Poincaré map samples, the free
//! coordinates of the map, the mode at the section and the coordinate that measures the
//! distance travelled. Each model answers it in its own file ([`crate::models::ModelInfo`]
//! `cycle`, and [`crate::models::Model::cycle_spec`] when parameters change it).

use super::Section;
use crate::hybrid::Mode;

/// Where a model's limit cycle is sampled and which coordinates its map acts on.
#[derive(Debug, Clone, PartialEq)]
pub struct CycleSpec {
    /// The Poincaré section (for a walker: just after heel strike).
    pub section: Section,
    /// State indices the map acts on (the others are fixed by the section or neutral).
    pub free: Vec<usize>,
    /// The mode the map starts in, at the section.
    pub mode: Mode,
    /// The state index that measures the distance travelled (neutral for the map; set
    /// to 0 at the section), for step length, speed and cost of transport.
    pub distance: Option<usize>,
}

impl CycleSpec {
    /// The cycle of a walker or a wheel: sampled just after jump `guard` of `section_mode`,
    /// the map starting in `mode`, acting on `free`, with the distance at `distance`.
    pub fn after_jump(
        section_mode: Mode,
        guard: usize,
        mode: Mode,
        free: Vec<usize>,
        distance: Option<usize>,
    ) -> Self {
        CycleSpec {
            section: Section::Event {
                mode: section_mode,
                guard,
            },
            free,
            mode,
            distance,
        }
    }
}
