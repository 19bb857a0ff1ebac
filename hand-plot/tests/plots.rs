//! `Outline::palm` bounds the base's boxes; each plot writes a PNG of its
//! documented size that decodes, with ink of more than one colour on it; a
//! PNG that cannot be written is an error naming the plot and its path.

use hand_kinematics::{builtin, Shape};
use hand_plot::Outline;
use nalgebra::{Point3, Vector3};

#[test]
fn the_palm_outline_bounds_every_corner_of_the_base_boxes() {
    let model = builtin::seed_hand().unwrap();
    let outline = Outline::palm(&model).expect("seed_hand has a palm");
    let mut found = false;
    for g in model.geometries().iter().filter(|g| g.parent.is_none()) {
        if let Shape::Cuboid { half_extents: h } = &g.shape {
            found = true;
            for k in 0..8 {
                let s = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
                let corner = g.placement.transform_point(&Point3::from(Vector3::new(
                    s(1) * h.x,
                    s(2) * h.y,
                    s(4) * h.z,
                )));
                for a in 0..3 {
                    assert!(outline.min[a] <= corner[a] + 1e-15, "{corner}");
                    assert!(outline.max[a] >= corner[a] - 1e-15, "{corner}");
                }
            }
        }
    }
    assert!(found, "seed_hand's palm is a box");
    // seed_hand.toml's palm: 80 × 85 × 20 mm centred at (0, 0, −12) mm.
    let (lo, hi) = ([-0.040, -0.0425, -0.022], [0.040, 0.0425, -0.002]);
    for a in 0..3 {
        assert!(outline.min[a] <= lo[a] + 1e-12, "{:?}", outline);
        assert!(outline.max[a] >= hi[a] - 1e-12, "{:?}", outline);
    }
}

/// The PNGs (feature `png`).
#[cfg(feature = "png")]
mod png_files {
    use std::path::PathBuf;

    use hand_dynamics::{IntegratorKind, Simulator};
    use hand_experiments::current_grasp::{run_current_grasp, CurrentGraspConfig};
    use hand_kinematics::{builtin, sample_workspace, Data, WorkspaceOptions};
    use hand_plot::{
        plot_current_grasp, plot_force_prediction, plot_trajectory, plot_workspace, ForceSeries,
        Outline,
    };
    use nalgebra::Point3;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("hand-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    /// Width, height and the number of distinct RGB colours of the PNG at `path`.
    fn decoded(path: &PathBuf) -> (u32, u32, usize) {
        let decoder =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let mut pixels = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut pixels).unwrap();
        let step = info.color_type.samples();
        let mut colours: Vec<[u8; 3]> = pixels[..info.buffer_size()]
            .chunks(step)
            .map(|p| [p[0], p[1], p[2]])
            .collect();
        colours.sort_unstable();
        colours.dedup();
        (info.width, info.height, colours.len())
    }

    #[test]
    fn workspace_plot_is_1800_by_720() {
        let model = builtin::seed_hand().unwrap();
        let clouds = sample_workspace(
            &model,
            &mut Data::new(&model),
            &WorkspaceOptions::new(200, 0),
        )
        .unwrap();
        let palm = Outline {
            min: Point3::new(-0.04, -0.04, -0.01),
            max: Point3::new(0.04, 0.04, 0.0),
        };
        let path = scratch("workspace.png");
        plot_workspace(&path, "seed_hand", &clouds, Some(&palm)).unwrap();
        let (w, h, colours) = decoded(&path);
        assert_eq!((w, h), (1800, 720));
        assert!(colours > 5, "{colours}");
    }

    #[test]
    fn trajectory_plot_is_1400_by_1000() {
        let model = builtin::seed_finger().unwrap();
        let mut sim =
            Simulator::new(model.clone(), IntegratorKind::ImplicitVelocity, 1e-3).unwrap();
        let trajectory = sim.run(0.1, |_, _, _, tau| tau.fill(0.0)).unwrap();
        let path = scratch("trajectory.png");
        plot_trajectory(&path, "falling finger", &model, &trajectory).unwrap();
        let (w, h, colours) = decoded(&path);
        assert_eq!((w, h), (1400, 1000));
        assert!(colours > 5, "{colours}");
    }

    #[test]
    fn force_prediction_plot_is_1600_by_900() {
        let series: Vec<ForceSeries> = (0..3)
            .map(|k| ForceSeries {
                name: format!("recording {k}"),
                measured: (0..50).map(|i| (0.1 * i as f64).sin().abs()).collect(),
                predicted: (0..50)
                    .map(|i| 0.9 * (0.1 * i as f64).sin().abs())
                    .collect(),
            })
            .collect();
        let path = scratch("force.png");
        plot_force_prediction(&path, "EMG → force", &series).unwrap();
        let (w, h, colours) = decoded(&path);
        assert_eq!((w, h), (1600, 900));
        assert!(colours > 5, "{colours}");
    }

    #[test]
    fn current_grasp_plot_is_1400_by_1200() {
        let model = builtin::modular_hand().unwrap();
        let mut config = CurrentGraspConfig::default();
        config.duration = 0.6;
        config.release_at = 0.5;
        let grasp = run_current_grasp(&model, &config).unwrap();
        let path = scratch("current_grasp.png");
        plot_current_grasp(&path, "current grasp", &grasp.run, &grasp.report).unwrap();
        let (w, h, colours) = decoded(&path);
        assert_eq!((w, h), (1400, 1200));
        assert!(colours > 5, "{colours}");
    }

    #[test]
    fn an_unwritable_png_names_the_plot_and_the_path() {
        let model = builtin::seed_finger().unwrap();
        let mut sim =
            Simulator::new(model.clone(), IntegratorKind::ImplicitVelocity, 1e-3).unwrap();
        let trajectory = sim.run(0.01, |_, _, _, tau| tau.fill(0.0)).unwrap();
        let path = PathBuf::from("/nonexistent-dir/t.png");
        let e = plot_trajectory(&path, "t", &model, &trajectory).unwrap_err();
        assert_eq!(e.what, "simulation plot");
        assert_eq!(e.path, path);
        assert!(e.to_string().contains("/nonexistent-dir/t.png"), "{e}");
    }
}
