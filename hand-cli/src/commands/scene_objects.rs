//! The `--object` values of `collide` and `view`, as kinematic scene objects
//! ([`hand_sim::scene_objects`]: the grasp's object grammar with a centre
//! `px`, `py`, `pz`; the deprecated `sphere:x,y,z,r` / `box:x,y,z,hx,hy,hz`
//! in mm read with a warning).

use hand_sim::scene_objects::scene_objects;
use hand_sim::SimError;
use hand_view::SceneObject;

use crate::error::{CliError, CliResult};

/// The scene objects of the `--object` values, with a `warning:` line on
/// standard error for each value in the deprecated form.
pub fn parse_objects(specs: &[String]) -> CliResult<Vec<SceneObject>> {
    let mut objects = Vec::new();
    for (i, spec) in specs.iter().enumerate() {
        let argument = format!("--object `{spec}`");
        let parsed = scene_objects(i, spec).map_err(|e| match e {
            SimError::ObjectSpec { spec: s, reason } if s == *spec => {
                CliError::argument(&argument, reason)
            }
            other => CliError::argument(&argument, other.to_string()),
        })?;
        if let Some(warning) = parsed.warning {
            eprintln!("warning: {argument}: {warning}");
        }
        objects.extend(parsed.objects);
    }
    Ok(objects)
}
