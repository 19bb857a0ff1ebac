//! A 3D view of a hand as one HTML page: the model's geometry, frames and
//! fingertips, a slider per coordinate, a recorded run played back with
//! fingertip trails and plots, objects coloured by contact (white none,
//! yellow one finger, green several), a simulated grasp (the object moving
//! with its contact points and force arrows), and the witness points of a
//! collision report.
//!
//! Every pose in the page comes from [`hand_kinematics`]: a run's body poses
//! are computed here and embedded; the coordinate sliders drive a small FK
//! kernel (`web/src/kinematics.js`) over the exported kinematic tree
//! ([`KinematicTree`]), whose poses equal [`hand_kinematics::forward_kinematics()`]
//! to rounding (the browser tests check 1e-9). The page loads three.js
//! ([`three_js::THREE_VERSION`]) from its package CDN with subresource
//! integrity, or inlines it from the npm package of `web/` for offline use.
//!
//! ```no_run
//! use hand_view::{page_html, Scene, ThreeSource};
//! let model = hand_kinematics::builtin::seed_hand()?;
//! let scene = Scene::new(&model)?;
//! std::fs::write("view.html", page_html(&scene, &ThreeSource::Cdn)?)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

mod contacts;
mod error;
mod kinematic_tree;
mod motion;
mod page;
mod recorded_object;
mod scene;
mod shapes;
pub mod three_js;

pub use contacts::{sample_contacts, SampleContacts};
pub use error::{Result, ViewError};
pub use hand_check::{InputError, InputErrorSource};
pub use hand_kinematics::SceneObject;
pub use kinematic_tree::{CoordinateRange, FrameRecord, JointRecord, KinematicTree};
pub use motion::{Motion, MotionOptions};
pub use page::page_html;
pub use recorded_object::RecordedObject;
pub use scene::{Scene, WitnessPair};
pub use shapes::ViewShape;
pub use three_js::ThreeSource;
