//! The plan: what a run does, as plain serialisable data.

use serde::{Deserialize, Serialize};

use super::PipelineError;
use crate::input::cases::Cases;
use crate::metrics::{self, insertion::IlQuantity};
use crate::model::Design;
use crate::report::{BaselineChoice, Kind};
use crate::rules::{Limit, RuleSet};

/// One design of a plan: the validated design and the file it was read from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlannedDesign {
    /// The file as the user named it (for a design built in code, whatever names its origin).
    pub file: String,
    /// The validated design.
    pub design: Design,
}

/// What the train does on the track in the solves of a run. Every design of the plan is
/// solved once per load case.
// A plan holds one load case, so the size of the larger variant costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum LoadCase {
    /// Each design's own train, speed and irregularity, as its file gives them: one solve per
    /// design.
    #[default]
    OwnTrain,
    /// A load-case file (`--cases FILE`): every design under every speed × irregularity case
    /// (and the file's train, if it names one). Each rule is judged on its worst case
    /// ([`super::judge`]).
    Cases(Cases),
}

impl LoadCase {
    /// Load cases per design (1 for [`LoadCase::OwnTrain`]).
    pub fn count(&self) -> usize {
        match self {
            LoadCase::OwnTrain => 1,
            LoadCase::Cases(c) => c.count(),
        }
    }

    /// The designs as solved under this load case, load case by load case (speed by speed,
    /// irregularity case by case within a speed), every design of the plan under each: design
    /// `d` under case `k` is entry `k · designs + d`.
    pub fn designs(&self, plan: &Plan) -> Vec<Design> {
        (0..self.count())
            .flat_map(|k| self.designs_of_case(plan, k))
            .collect()
    }

    /// Design `d` of the plan under load case `k`.
    pub fn design_of(&self, plan: &Plan, d: usize, k: usize) -> Design {
        let pd = &plan.designs[d];
        match self {
            LoadCase::OwnTrain => pd.design.clone(),
            LoadCase::Cases(c) => c.apply(&pd.design, d, k),
        }
    }

    /// Design `d` of the plan under load case `k` as the cost model and the planning of a run
    /// see it, without copying its realisations: a [`crate::model::skeleton`] with the load
    /// case's train and speed, and the counts of its irregularity cases.
    pub fn light_of(&self, plan: &Plan, d: usize, k: usize) -> (Design, crate::model::Load) {
        let pd = &plan.designs[d].design;
        match self {
            LoadCase::OwnTrain => {
                let load = crate::model::Load::of(pd);
                (crate::model::skeleton(pd, &load), load)
            }
            LoadCase::Cases(c) => {
                let load = c.load(d, k);
                let mut out = crate::model::skeleton(pd, &load);
                if let Some(t) = &c.train {
                    out.train = t.clone();
                }
                out.train.speed = c.label(k).0;
                (out, load)
            }
        }
    }

    /// The plan's designs under load case `k`, plan order.
    pub fn designs_of_case(&self, plan: &Plan, k: usize) -> Vec<Design> {
        match self {
            LoadCase::OwnTrain => plan.designs.iter().map(|d| d.design.clone()).collect(),
            LoadCase::Cases(c) => plan
                .designs
                .iter()
                .enumerate()
                .map(|(d, pd)| c.apply(&pd.design, d, k))
                .collect(),
        }
    }
}

/// Options of a run, as data.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct PlanOptions {
    /// Count warnings as failures (`--deny-warnings`).
    pub deny_warnings: bool,
    /// Draw the one-third-octave insertion loss of this quantity against the baseline
    /// (`compare --figure`); needs a baseline.
    pub insertion_loss_figure: Option<IlQuantity>,
    /// Draw the figures of the tender annex (`--report DIR`): overlaid for every design, and
    /// per design when there are several.
    pub annex_figures: bool,
    /// Let the reference's verdict on the absolute rules set the exit status too
    /// (`--judge-baseline`); by default only the candidates' does.
    #[serde(default)]
    pub judge_baseline: bool,
    /// How the baseline was chosen (named, or the first design by default), for the report.
    #[serde(default)]
    pub baseline_choice: BaselineChoice,
}

/// What a run does: the designs, the rules, the baseline, the load case and the options. Plain
/// data, independent of the process that built it: it round-trips through serde (see
/// [`Plan::to_json`]), so it can be stored or run elsewhere.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Plan {
    /// Which command's report (check: one design; compare: ranked, with a baseline).
    pub kind: Kind,
    /// The designs, in the order the report lists them before ranking.
    pub designs: Vec<PlannedDesign>,
    /// The rules, with the files they came from (`rules.files`).
    pub rules: RuleSet,
    /// Index of the baseline design: the reference of relative rules, not a candidate (not
    /// ranked, relative rules not evaluated on it, not gated unless `judge_baseline`). `None`:
    /// every design is a candidate and relative rules are skipped.
    pub baseline: Option<usize>,
    /// What the train does in the solves.
    pub load_case: LoadCase,
    /// Options.
    pub options: PlanOptions,
}

impl Plan {
    /// A `check` plan: one design, no baseline.
    pub fn check(design: PlannedDesign, rules: RuleSet) -> Plan {
        Plan {
            kind: Kind::Check,
            designs: vec![design],
            rules,
            baseline: None,
            load_case: LoadCase::default(),
            options: PlanOptions::default(),
        }
    }

    /// A `check` plan against a reference: the design, judged with relative rules against
    /// `reference` (`check --baseline`), which is design 1 of the plan.
    pub fn check_against(design: PlannedDesign, reference: PlannedDesign, rules: RuleSet) -> Plan {
        Plan {
            kind: Kind::Check,
            designs: vec![design, reference],
            rules,
            baseline: Some(1),
            load_case: LoadCase::default(),
            options: PlanOptions {
                baseline_choice: BaselineChoice::Named,
                ..PlanOptions::default()
            },
        }
    }

    /// A `compare` plan: several designs ranked, design `baseline` the reference.
    pub fn compare(designs: Vec<PlannedDesign>, rules: RuleSet, baseline: usize) -> Plan {
        Plan {
            kind: Kind::Compare,
            designs,
            rules,
            baseline: Some(baseline),
            load_case: LoadCase::default(),
            options: PlanOptions::default(),
        }
    }

    /// The plan as JSON (every number exact: it reads back bit for bit).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a plan is plain data")
    }

    /// A plan read back from [`Plan::to_json`], checked with [`Plan::validate`].
    ///
    /// # Errors
    /// [`PipelineError::Plan`] if the text is not a plan or the plan does not hold together.
    pub fn from_json(text: &str) -> Result<Plan, PipelineError> {
        let plan: Plan =
            serde_json::from_str(text).map_err(|e| PipelineError::Plan(e.to_string()))?;
        plan.validate()?;
        Ok(plan)
    }

    /// Checks that the plan holds together: at least one design, designs with different names, a
    /// baseline that exists, rules
    /// whose measure matches their limit, a baseline for the insertion-loss figure. A plan built
    /// by [`Plan::check`] or [`Plan::compare`] from loaded files always does.
    ///
    /// # Errors
    /// [`PipelineError::Plan`] saying what is wrong.
    pub fn validate(&self) -> Result<(), PipelineError> {
        let bad = |m: String| Err(PipelineError::Plan(m));
        if self.designs.is_empty() {
            return bad("the plan has no designs".into());
        }
        if let Some(b) = self.baseline
            && b >= self.designs.len()
        {
            return bad(format!(
                "baseline {b} is not one of the {} designs",
                self.designs.len()
            ));
        }
        for (i, d) in self.designs.iter().enumerate() {
            if let Some(first) = self.designs[..i]
                .iter()
                .find(|o| o.design.name == d.design.name)
            {
                return bad(format!(
                    "design `{}` of {} has the same name as the design of {}",
                    d.design.name,
                    crate::fmt::escape::path(&d.file),
                    crate::fmt::escape::path(&first.file)
                ));
            }
        }
        if let LoadCase::Cases(c) = &self.load_case {
            if c.speeds.is_empty() || c.irregularities.is_empty() {
                return bad("the load cases name no speed or no irregularity case".into());
            }
            if let Some(i) = c
                .irregularities
                .iter()
                .find(|i| i.per_design.len() != self.designs.len())
            {
                return bad(format!(
                    "irregularity case `{}` was validated for {} designs, the plan has {}",
                    i.name,
                    i.per_design.len(),
                    self.designs.len()
                ));
            }
        }
        if self.options.insertion_loss_figure.is_some() && self.baseline.is_none() {
            return bad("the insertion-loss figure needs a baseline".into());
        }
        for r in &self.rules.rules {
            let consistent = match r.limit {
                Limit::InsertionLoss { quantity, .. } => r.metric == quantity.measure_id(),
                _ => metrics::find(r.metric).is_some(),
            };
            if !consistent {
                return bad(format!(
                    "rule `{}` measures `{}`, which its limit cannot judge",
                    r.id, r.metric
                ));
            }
        }
        Ok(())
    }
}
