//! The distance query over all checked pairs at the posture held in `Data`.

use super::collision_model::CollisionModel;
use super::distance::{check_pose, signed_distance, EpaWorkspace, RawSeparation};
use super::parry_conversion::pose_to_parry;
use super::report::{ColliderId, CollisionOptions, CollisionReport, PairDistance, QueryWorkspace};
use crate::data::Data;
use crate::error::Result;
use crate::model::Model;

impl CollisionModel {
    /// A report buffer sized for the current pairs and objects, for
    /// [`CollisionModel::self_collision_into`].
    pub fn new_report(&self) -> CollisionReport {
        let mut report = CollisionReport::default();
        self.prepare_report(&mut report);
        report
    }

    /// Sizes `report` for the current pairs and objects (allocates only when
    /// the sizes changed).
    pub(crate) fn prepare_report(&self, report: &mut CollisionReport) {
        let n = self.entry_count();
        report.entries.resize(n, PairDistance::placeholder());
        report.entries.truncate(n);
        report.self_count = self.pairs.len();
        let g = self.geometries.len();
        report
            .workspace
            .poses
            .resize(g, parry3d_f64::math::Pose::IDENTITY);
        report.workspace.poses.truncate(g);
        if report.workspace.epa.is_none() {
            report.workspace.epa = Some(EpaWorkspace::new());
        }
        if report.closest.is_some_and(|k| k >= n) {
            report.closest = None;
        }
    }

    /// Signed distance d, world witness points and the colliding flag
    /// (d < ε) of every checked pair at the posture whose world poses are in
    /// `data` (call [`crate::forward_kinematics()`] first), plus every
    /// geometry–object pair. Returns the internal report.
    ///
    /// d is the minimum distance ‖p_A − p_B‖ when apart and minus the
    /// penetration depth when overlapping: exact for sphere/capsule pairs,
    /// EPA's estimate when the cores of box, cylinder or hull shapes overlap.
    ///
    /// Cost: G pose products and one GJK per pair (P + G·O for P pairs, G
    /// geometries, O objects); no allocation (the report is preallocated; only
    /// an EPA penetration deeper in polytope size than any before may grow its
    /// buffers).
    pub fn self_collision(
        &mut self,
        model: &Model,
        data: &Data,
        options: &CollisionOptions,
    ) -> Result<&CollisionReport> {
        let mut report = std::mem::take(&mut self.report);
        let result = self.self_collision_into(model, data, options, &mut report);
        self.report = report;
        result.map(|()| &self.report)
    }

    /// [`CollisionModel::self_collision`] into a caller's report (from
    /// [`CollisionModel::new_report`]; resized if the pairs or objects changed
    /// since). Takes `&self`, so several threads can query one checker, each
    /// with its own report.
    pub fn self_collision_into(
        &self,
        model: &Model,
        data: &Data,
        options: &CollisionOptions,
        report: &mut CollisionReport,
    ) -> Result<()> {
        options.validate()?;
        self.check_model(model, data)?;
        self.prepare_report(report);
        self.update_poses(data, &mut report.workspace)?;
        report.tolerance = options.tolerance;
        let mut closest: Option<(usize, f64)> = None;
        for k in 0..report.entries.len() {
            let raw = self.evaluate_entry(k, &mut report.workspace);
            let (first, second) = self.entry_colliders(k);
            report.entries[k] = PairDistance {
                first: ColliderId::Geometry(first),
                second,
                separation: raw.to_separation(),
                colliding: raw.distance < options.tolerance,
            };
            if closest.is_none_or(|(_, d)| raw.distance < d) {
                closest = Some((k, raw.distance));
            }
        }
        report.closest = closest.map(|(k, _)| k);
        Ok(())
    }

    /// World parry poses of all geometries from the body poses in `data`
    /// (which must be finite: `Data`'s fields are public).
    pub(crate) fn update_poses(&self, data: &Data, workspace: &mut QueryWorkspace) -> Result<()> {
        for (pose, g) in workspace.poses.iter_mut().zip(&self.geometries) {
            let world = data.body_pose(g.parent) * g.placement;
            check_pose(
                || format!("world pose of geometry `{}` in data", g.name),
                &world,
            )?;
            *pose = pose_to_parry(&world);
        }
        Ok(())
    }

    /// Signed distance of report entry `k` with the poses in `workspace`.
    pub(crate) fn evaluate_entry(&self, k: usize, workspace: &mut QueryWorkspace) -> RawSeparation {
        let epa = workspace.epa.get_or_insert_with(EpaWorkspace::new);
        let (a, second) = self.entry_colliders(k);
        let shape_a = &self.geometries[a].shape.shape;
        match second {
            ColliderId::Geometry(b) => signed_distance(
                &workspace.poses[a],
                shape_a,
                &workspace.poses[b],
                &self.geometries[b].shape.shape,
                epa,
            ),
            ColliderId::Object(o) => {
                let object = &self.objects[o];
                signed_distance(
                    &workspace.poses[a],
                    shape_a,
                    &pose_to_parry(&object.parry_frame()),
                    &object.shape.shape,
                    epa,
                )
            }
        }
    }
}
