//! Grasp analysis: contacts, friction cones, the grasp matrix and hand
//! Jacobian, force closure and the Ferrari–Canny quality, and the
//! contact-force distribution that balances an object wrench.

pub mod contact;
pub mod force_distribution;
pub mod friction_cone;
pub mod grasp_matrix;
pub mod hull;
mod quality_report;
pub mod wrench_space;

pub use contact::{tangent_basis, Contact, ContactModel};
pub use force_distribution::{distribute_forces, DistributionObjective, ForceDistribution};
pub use friction_cone::FrictionCone;
pub use grasp_matrix::{contact_wrench, grasp_matrix, hand_jacobian};
pub use quality_report::GraspQualityReport;
pub use wrench_space::{
    grasp_quality, grasp_quality_under_loads, is_force_closure, primitive_wrenches, GraspQuality,
    GraspQualityOptions,
};
