//! The bench's report and its table: per object, trials held, the rate and
//! paper 003's rate, the failed pushes.

use std::fmt;

use hand_sim::grasp_bench::ObjectSuccess;
use serde::Serialize;

use super::BenchStart;

/// The success of each object over its trials ([`super::run_grasp_bench`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GraspBenchReport {
    /// The hand model's name.
    pub model: String,
    /// The closing law's name.
    pub controller: String,
    /// Where the trials started.
    #[serde(skip)]
    pub start: BenchStart,
    /// Trials per object.
    pub trials: usize,
    /// Each object's success, with paper 003's rate where Table 3 has one.
    pub objects: Vec<ObjectSuccess>,
}

impl GraspBenchReport {
    /// How the trials started, as the table's title says it.
    fn start_label(&self) -> String {
        match self.start {
            BenchStart::PalmUp => String::new(),
            BenchStart::Pick => ", picked from the table".to_string(),
            BenchStart::Planned {
                verify: Some(k),
                perturb,
                ..
            } => {
                let perturbed = if perturb > 0 {
                    format!(" ({perturb} perturbed rollouts each)")
                } else {
                    String::new()
                };
                format!(", planned starts verified over the {k} best{perturbed}")
            }
            BenchStart::Planned { verify: None, .. } => ", planned starts".to_string(),
        }
    }
}

impl fmt::Display for GraspBenchReport {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            out,
            "{} ({}{}): {} randomised trials per object",
            self.model,
            self.controller,
            self.start_label(),
            self.trials
        )?;
        writeln!(
            out,
            "  {:<18} {:>6} {:>8} {:>9}  failed pushes",
            "object", "held", "rate", "paper 003"
        )?;
        for r in &self.objects {
            writeln!(
                out,
                "  {:<18} {:>6} {:>7.0}% {:>9}  {}",
                r.object,
                format!("{}/{}", r.held, r.trials),
                100.0 * r.rate,
                r.paper_rate
                    .map(|p| format!("{:.0}%", 100.0 * p))
                    .unwrap_or_else(|| "–".into()),
                r.failures.join(" ")
            )?;
            if let Some(e) = &r.first_error {
                writeln!(
                    out,
                    "    {} trial(s) stopped with an error, the first: {e}",
                    r.errors
                )?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn success(object: &str, held: usize, paper_rate: Option<f64>) -> ObjectSuccess {
        ObjectSuccess {
            object: object.into(),
            trials: 4,
            held,
            rate: held as f64 / 4.0,
            paper_rate,
            mean_displacement: 0.0,
            failures: vec!["+x".into(); 4 - held],
            errors: 0,
            first_error: None,
        }
    }

    #[test]
    fn the_table_sets_each_rate_beside_the_papers() {
        let report = GraspBenchReport {
            model: "modular_hand".into(),
            controller: "pd".into(),
            start: BenchStart::Planned {
                verify: Some(3),
                perturb: 2,
                rank_by_load: false,
            },
            trials: 4,
            objects: vec![
                success("rubber-ball", 3, Some(0.95)),
                success("card", 4, None),
            ],
        };
        let text = report.to_string();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "modular_hand (pd, planned starts verified over the 3 best (2 perturbed rollouts each)): 4 randomised trials per object"
        );
        assert!(
            lines[2].contains("3/4") && lines[2].contains("75%"),
            "{}",
            lines[2]
        );
        assert!(
            lines[2].contains("95%") && lines[2].ends_with("+x"),
            "{}",
            lines[2]
        );
        assert!(
            lines[3].contains("100%") && lines[3].contains('–'),
            "{}",
            lines[3]
        );
        assert_eq!(lines.len(), 4);
    }
}
