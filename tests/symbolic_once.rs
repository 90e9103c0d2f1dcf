//! One symbolic analysis of the bordered solver per model: `modes` (shift
//! search, Lanczos, Sturm check), a 60-speed stability scan and a
//! transient refill and refactorise on the model's analysis
//! (`LinearModel::symbolic`) instead of redoing the ordering and profile.
//! The count is per thread (`gallop::linalg::symbolic_analyses`), so tests
//! running side by side do not see each other's.

use gallop::assemble::LinearModel;
use gallop::linalg::symbolic_analyses;
use gallop::modal::{self, Method, ModalOptions};
use gallop::model::Section;
use gallop::stability::{Stability, StabilityOptions};
use gallop::transient::{Discard, Transient};
use std::path::Path;

fn shipped() -> Section {
    Section::from_file(Path::new("meshes/three-span-section.toml")).expect("shipped case")
}

/// The analyses `run` does.
fn analyses(run: impl FnOnce()) -> usize {
    let before = symbolic_analyses();
    run();
    symbolic_analyses() - before
}

#[test]
fn modes_analyse_the_model_once() {
    let section = shipped();
    let state = gallop::statics::solve(&section).unwrap();
    let count = analyses(|| {
        let model = LinearModel::new(&section, &state);
        let mut options = ModalOptions::new(20);
        options.method = Method::Lanczos;
        let modes = modal::solve(&model, &options).unwrap();
        assert_eq!(modes.modes.len(), 20);
    });
    assert_eq!(count, 1);
}

#[test]
fn a_sixty_speed_stability_scan_analyses_the_model_once() {
    let section = shipped();
    let count = analyses(|| {
        // One thread, so that the per-thread count sees every speed.
        let options = StabilityOptions {
            parallel: false,
            ..StabilityOptions::default()
        };
        let analysis = Stability::prepare(section, 0.0, options).unwrap();
        let speeds: Vec<f64> = (0..60).map(|i| 0.5 * i as f64).collect();
        let scan = analysis.scan(&speeds).unwrap();
        assert!(!scan.branches.is_empty());
    });
    assert_eq!(count, 1);
}

#[test]
fn a_transient_analyses_the_model_once_for_either_scheme() {
    let text = std::fs::read_to_string("meshes/three-span-section.toml").unwrap();
    for scheme in ["newmark", "rk4"] {
        let dt = if scheme == "rk4" { "0.0005" } else { "0.02" };
        let text = text
            .replace("duration = 300.0", "duration = 1.0")
            .replace("scheme = \"newmark\"", &format!("scheme = \"{scheme}\""))
            .replace("dt = 0.02 ", &format!("dt = {dt} "))
            .replace(
                "table = \"aero/",
                concat!("table = \"", env!("CARGO_MANIFEST_DIR"), "/meshes/aero/"),
            );
        let count = analyses(|| {
            let section = Section::from_toml(&text, "test").unwrap();
            let mut t = Transient::prepare(section).unwrap();
            let outcome = t.run(&mut Discard, |_| ()).unwrap();
            assert!(outcome.failure.is_none(), "{scheme}");
        });
        assert_eq!(count, 1, "{scheme}");
    }
}
