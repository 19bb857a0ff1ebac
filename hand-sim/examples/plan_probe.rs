use hand_sim::grasp::{run_grasp, GraspConfig, GraspPlacement};
use hand_sim::plan::{plan_grasps, PlanOptions, DEFAULT_SQUEEZE};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let model_name = args.get(1).map(String::as_str).unwrap_or("modular_hand");
    let model = hand_kinematics::builtin::load(model_name).unwrap();
    let objects: Vec<&str> = args.get(2).map(|s| s.split(',').collect()).unwrap_or(vec![
        "plastic-cylinder",
        "rubber-ball",
        "metal-tool",
        "fragile-box",
        "irregular-object",
        "card",
        "cup",
    ]);
    let sim = args.get(3).is_some();
    for name in objects {
        let object: hand_sim::SimObject = name.parse().unwrap();
        let t = Instant::now();
        let plans = plan_grasps(&model, &object, &PlanOptions::default());
        let dt = t.elapsed().as_secs_f64();
        match plans {
            Ok(p) => {
                let b = &p.plans[0];
                println!("{name}: {:.3} s, cand {} closed {} scored {} unscorable {}; best {:?} eps {:.4} fingers {:?} contacts {}",
                    dt, p.candidates, p.closed, p.scored, p.unscorable, b.kind, b.epsilon, b.fingers_in_contact, b.contacts.len());
                for pl in &p.plans {
                    println!(
                        "   eps {:.4} {:?} {:?} n={}",
                        pl.epsilon,
                        pl.kind,
                        pl.fingers_in_contact,
                        pl.contacts.len()
                    );
                }
                if sim {
                    let config = GraspConfig::default();
                    let placement = b.placement(&model, &object, DEFAULT_SQUEEZE).unwrap();
                    match run_grasp(&model, &object, &placement, &config) {
                        Ok(o) => println!(
                            "   plan: held {} disp {:.1} mm rot {:.1} pen {:.2} mm failed {:?}",
                            o.held,
                            o.displacement * 1e3,
                            o.rotation_deg,
                            o.max_penetration * 1e3,
                            o.failed_push
                        ),
                        Err(e) => println!("   plan: error {e}"),
                    }
                    let placement = GraspPlacement::new(&model, &object).unwrap();
                    match run_grasp(&model, &object, &placement, &config) {
                        Ok(o) => println!(
                            "   default: held {} disp {:.1} mm rot {:.1} pen {:.2} mm failed {:?}",
                            o.held,
                            o.displacement * 1e3,
                            o.rotation_deg,
                            o.max_penetration * 1e3,
                            o.failed_push
                        ),
                        Err(e) => println!("   default: error {e}"),
                    }
                }
            }
            Err(e) => println!("{name}: {:.3} s: {e}", dt),
        }
    }
}
