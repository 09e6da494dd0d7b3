//! The cases of Li & Li (2017): the three-phase dam break, the collision of a sphere
//! with a wall through a liquid film, and the spouted bed.

pub mod collision;
pub mod dam_break;
pub mod spout;
