//! The `seep` command and its scene files: example scenes classify as the report found, run and
//! write what they name; bad files give errors with line and key; sharded sweeps merge to the
//! same bytes as an unsharded one.

use seep::scene::{Model, Regime, Scene, classify, run};
use std::path::{Path, PathBuf};
use std::process::Command;

fn scene(name: &str) -> Scene {
    Scene::read(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(name)).unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Report L373: r = 50 µm invades by capillarity; L385/Fig 85: 0.05 µm fractures at σ'_v = 3 MPa.
#[test]
fn classify_picks_the_reports_regimes() {
    let coarse = classify(&scene("capillary-fine-sand.toml")).unwrap();
    assert_eq!(coarse.regime, Regime::CapillaryFingering);
    assert_eq!(coarse.model, Model::InvasionPercolation);
    let clay = classify(&scene("fracture-clay.toml")).unwrap();
    assert_eq!(clay.regime, Regime::Fracturing);
    assert_eq!(clay.model, Model::GrainDem);
    // The crossover radius sits within a factor 3 of the report's 0.1 µm (V6).
    let r_x = coarse.groups.iter().find(|g| g.symbol == "r_x").unwrap().value;
    assert!(r_x > 0.1e-6 / 3.0 && r_x < 0.3e-6, "r_x = {r_x}");
}

#[test]
fn the_dissociation_scene_runs_and_writes_its_outputs() {
    let out = scratch("dissociation-pore");
    let summary = run(&scene("dissociation-pore.toml"), &out).unwrap();
    assert_eq!(summary.classification.model, Model::DissociationCluster);
    for f in &summary.outputs {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let ratio = summary.results.iter().find(|(n, _)| n == "max_pressure_ratio").unwrap().1;
    assert!(ratio <= 1.0, "p_g/P_eq = {ratio}");
    let csv = std::fs::read_to_string(out.join("gas_pressure.csv")).unwrap();
    assert_eq!(csv.lines().count(), 201);
}

#[test]
fn bad_scene_files_name_the_line_and_key() {
    let path = Path::new("bad.toml");
    let text = "name = \"x\"\n[sediment]\ngrain_radius = \"50 furlongs\"\n";
    let err = Scene::from_toml(text, path).unwrap_err().to_string();
    assert!(
        err.contains("bad.toml") && err.contains("line 3") && err.contains("furlongs"),
        "{err}"
    );
    let unknown = "name = \"x\"\ngrain_radus = 1\n";
    let err = Scene::from_toml(unknown, path).unwrap_err().to_string();
    assert!(
        err.contains("unknown field `grain_radus`") && err.contains("expected one of"),
        "{err}"
    );
}

#[test]
fn a_model_that_has_not_landed_is_a_clear_error_and_writes_nothing() {
    let out = scratch("not-landed");
    let err = run(&scene("fracture-clay.toml"), &out).unwrap_err().to_string();
    assert!(err.contains("grain-dem"), "{err}");
    assert!(std::fs::read_dir(&out).unwrap().next().is_none(), "output written");
}

fn seep(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_seep")).args(args).output().unwrap()
}

/// Two shards run concurrently as separate processes, merged, equal an unsharded run bitwise;
/// `--resume` after a partial run finishes with the same table.
#[test]
fn sharded_sweeps_merge_to_the_unsharded_table() {
    let sweep = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/grain-size-sweep.toml");
    let sweep = sweep.to_str().unwrap();
    let whole = scratch("sweep-whole");
    assert!(seep(&["sweep", sweep, "--out", whole.to_str().unwrap()]).status.success());
    let sharded = scratch("sweep-sharded");
    let dir = sharded.to_str().unwrap();
    let children: Vec<_> = ["0/2", "1/2"]
        .iter()
        .map(|s| {
            Command::new(env!("CARGO_BIN_EXE_seep"))
                .args(["sweep", sweep, "--shard", s, "--out", dir])
                .spawn()
                .unwrap()
        })
        .collect();
    for mut c in children {
        assert!(c.wait().unwrap().success());
    }
    assert!(seep(&["sweep", "merge", dir]).status.success());
    let a = std::fs::read(whole.join("sweep.csv")).unwrap();
    assert_eq!(a, std::fs::read(sharded.join("sweep.csv")).unwrap());
    // Resume: drop two points, resume, same table.
    for i in [2, 5] {
        std::fs::remove_file(sharded.join(format!("points/{i}.json"))).unwrap();
    }
    let out = seep(&["sweep", sweep, "--resume", "--out", dir]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("ran 2 point(s)"));
    assert_eq!(a, std::fs::read(sharded.join("sweep.csv")).unwrap());
    // A bad shard is refused.
    assert!(!seep(&["sweep", sweep, "--shard", "2/2", "--out", dir]).status.success());
}

/// The capillary scene with a domain runs invasion percolation: the breakthrough capillary
/// pressure lies between the smallest and largest entry pressures of the lattice,
/// 2γ/((1 ± λ) r̄), and the pattern is fractal (box counting between 1.6 and 1.95).
#[test]
fn the_capillary_scene_runs_invasion_percolation() {
    let out = scratch("capillary-run");
    let scene = scene("capillary-fine-sand-run.toml");
    let summary = run(&scene, &out).unwrap();
    assert_eq!(summary.classification.model, Model::InvasionPercolation);
    for f in &summary.outputs {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let get = |name: &str| summary.results.iter().find(|(n, _)| n == name).unwrap().1;
    let (gamma, lambda) = (0.05, 0.3);
    let r_bar = 50e-6 * (2f64.sqrt() - 1.0);
    let pc = get("breakthrough_capillary_pressure_Pa");
    assert!(
        pc > 2.0 * gamma / ((1.0 + lambda) * r_bar) && pc < 2.0 * gamma / ((1.0 - lambda) * r_bar),
        "{pc}"
    );
    let d = get("fractal_dimension");
    assert!(d > 1.6 && d < 1.95, "D_f = {d}");
    assert!((get("lattice_size") - 200.0).abs() < 0.5);
}

/// Merging refuses an incomplete sweep, and a sweep directory refuses a different sweep.
#[test]
fn merge_refuses_missing_points_and_foreign_sweeps() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let sweep = dir.join("grain-size-sweep.toml");
    let out = scratch("sweep-partial");
    let o = out.to_str().unwrap();
    assert!(
        seep(&["sweep", sweep.to_str().unwrap(), "--shard", "0/3", "--out", o]).status.success()
    );
    let merged = seep(&["sweep", "merge", o]);
    assert!(!merged.status.success());
    assert!(String::from_utf8_lossy(&merged.stderr).contains("points present"));
    // Another sweep into the same directory is refused.
    let other = scratch("sweep-other-file").join("other.toml");
    std::fs::write(
        &other,
        format!(
            "scene = \"{}\"\nclassify_only = true\n[[axis]]\nkey = \"seed\"\nvalues = [1, 2]\n",
            dir.join("capillary-fine-sand.toml").display()
        ),
    )
    .unwrap();
    let refused = seep(&["sweep", other.to_str().unwrap(), "--out", o]);
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("another sweep"));
}

/// The example scenes, with what each must do: run (at reduced resolution) or, for a model whose
/// coupling has not landed, stop with an error that says so and write nothing.
fn example_scenes() -> Vec<(String, Scene)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut out: Vec<(String, Scene)> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .filter(|p| !std::fs::read_to_string(p).unwrap().contains("[[axis]]"))
        .map(|p| (p.file_stem().unwrap().to_string_lossy().into_owned(), Scene::read(&p).unwrap()))
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

/// The same scene at reduced resolution: coarser grids, shorter records, fewer grains and pores.
fn reduced(mut scene: Scene) -> Scene {
    use seep::core::{Length, Time};
    use seep::scene::Forcing;
    scene.domain.cells = scene.domain.cells.map(|c| (c / 2).max(8));
    scene.domain.grains = scene.domain.grains.map(|n| n.min(300));
    match &mut scene.forcing {
        Forcing::HydrostaticLoad { duration: Some(d), .. } => {
            *d = Time::from_si(d.si().min(20.0 * 86_400.0))
        }
        Forcing::Tides { duration, .. } => *duration = Some(Time::from_si(2.0 * 86_400.0)),
        Forcing::GasInjection { domain_size: Some(l), .. } => *l = Length::from_si(l.si() / 4.0),
        _ => {}
    }
    scene
}

#[test]
fn every_example_scene_runs_at_reduced_resolution_and_writes_the_outputs_it_names() {
    let scenes = example_scenes();
    let names: Vec<&str> = scenes.iter().map(|(n, _)| n.as_str()).collect();
    for wanted in ["lake-venting", "hydrate-ridge-tides", "sediment-k0", "dissociation-pore"] {
        assert!(names.contains(&wanted), "{wanted} missing from {names:?}");
    }
    let root = scratch("examples");
    for (name, scene) in scenes {
        let out = root.join(&name);
        let result = run(&reduced(scene), &out);
        if name == "fracture-clay" {
            // Fracturing needs grain-dem with pore fluids, which `seep run` does not drive yet.
            let err = result.unwrap_err().to_string();
            assert!(err.contains("grain-dem") && err.contains("not wired"), "{err}");
            assert!(!out.exists(), "{name}: output written by a failed run");
            continue;
        }
        let summary = result.unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(summary.outputs.last().map(String::as_str), Some("run.json"));
        for f in &summary.outputs {
            let len = std::fs::metadata(out.join(f)).map(|m| m.len()).unwrap_or(0);
            assert!(len > 0, "{name}: {f} missing or empty");
        }
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("run.json")).unwrap()).unwrap();
        for key in
            ["seep_version", "git_revision", "seed", "scene", "classification", "wall_time_s"]
        {
            assert!(json.get(key).is_some(), "{name}: run.json lacks {key}");
        }
        assert!(!json["classification"]["reasons"].as_array().unwrap().is_empty());
        let csv = summary.outputs.iter().any(|f| f.ends_with(".csv"));
        assert!(csv, "{name}: no CSV among {:?}", summary.outputs);
    }
    // Nothing but the output directories is left beside them (no staging directories).
    let left: Vec<String> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn classify_picks_the_venting_and_compaction_models_and_says_why() {
    let lake = classify(&scene("lake-venting.toml")).unwrap();
    assert_eq!((lake.model, lake.regime), (Model::LakeVenting, Regime::EpisodicVenting));
    let n_e = lake.groups.iter().find(|g| g.symbol == "N_e").unwrap().value;
    assert!((n_e - 5.0).abs() < 1e-9, "{n_e}");
    assert!(lake.reasons.iter().any(|r| r.contains("no hydrate is stable")), "{:?}", lake.reasons);
    let ridge = classify(&scene("hydrate-ridge-tides.toml")).unwrap();
    assert_eq!((ridge.model, ridge.regime), (Model::HydrateRidgeVenting, Regime::TidalVenting));
    let get = |c: &seep::scene::Classification, s: &str| {
        c.groups.iter().find(|g| g.symbol == s).unwrap().value
    };
    // Hand-checked base of the stability zone at Hydrate Ridge: 149.80 m (hydrate-kinetics).
    assert!((get(&ridge, "z_BHSZ") - 149.8).abs() < 0.1);
    // Eq 68 lands within 25 % of the report's ≈ 130 m plume (docs/conduit-venting.md).
    assert!((get(&ridge, "h_plume") / 130.0 - 1.0).abs() < 0.25);
    let k0 = classify(&scene("sediment-k0.toml")).unwrap();
    assert_eq!((k0.model, k0.regime), (Model::GrainDem, Regime::Compaction));
    assert!(k0.reasons.iter().any(|r| r.contains("no pore network")), "{:?}", k0.reasons);
}

/// V11 through the scene layer: the instantaneous and Darcy conduits give the same daily fluxes.
#[test]
fn lake_scene_conduit_forms_agree_in_daily_bins() {
    use seep::scene::ConduitFlow;
    let base = reduced(scene("lake-venting.toml"));
    let daily = |flow: ConduitFlow| {
        let out = scratch(&format!("lake-{flow:?}"));
        run(&Scene { conduit_flow: Some(flow), ..base.clone() }, &out).unwrap();
        std::fs::read_to_string(out.join("flux_daily.csv"))
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(1).unwrap().parse::<f64>().unwrap())
            .collect::<Vec<f64>>()
    };
    let (a, b) = (daily(ConduitFlow::Instantaneous), daily(ConduitFlow::Darcy));
    assert_eq!(a.len(), 20);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (ma, mb) = (mean(&a), mean(&b));
    let cov: f64 = a.iter().zip(&b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let var = |v: &[f64], m: f64| v.iter().map(|x| (x - m).powi(2)).sum::<f64>();
    let r = cov / (var(&a, ma) * var(&b, mb)).sqrt();
    assert!(r >= 0.95, "daily-bin correlation {r}");
}

/// A lake scene reads its load from a CSV beside the scene file; a bad CSV names file, line and
/// column; a CSV together with synthetic-record keys is refused.
#[test]
fn lake_scene_reads_a_csv_record_beside_the_scene_file() {
    let dir = scratch("lake-csv");
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    std::fs::copy(examples.join("lake-load-sample.csv"), dir.join("load.csv")).unwrap();
    let text = "name = \"lake-csv\"\n[sediment]\nebullition_number = 2.0\n\
                [forcing]\nkind = \"hydrostatic-load\"\ncsv = \"load.csv\"\n";
    std::fs::write(dir.join("lake.toml"), text).unwrap();
    let scene = Scene::read(&dir.join("lake.toml")).unwrap();
    let summary = run(&scene, &dir.join("out")).unwrap();
    let get = |name: &str| summary.results.iter().find(|(n, _)| n == name).unwrap().1;
    assert!(get("mass_balance_error") < 1e-9);
    let daily = std::fs::read_to_string(dir.join("out/flux_daily.csv")).unwrap();
    assert_eq!(daily.lines().count(), 4, "3 days of bins + header");
    std::fs::write(dir.join("load.csv"), "time [h],pressure [kPa]\n0,196\n1,oops\n").unwrap();
    let err = run(&scene, &dir.join("out2")).unwrap_err().to_string();
    assert!(
        err.contains("load.csv") && err.contains("line 3") && err.contains("pressure"),
        "{err}"
    );
    let both = text.replace("csv = \"load.csv\"", "csv = \"load.csv\"\nduration = \"2 d\"");
    let err = run(&Scene::from_toml(&both, &dir.join("lake.toml")).unwrap(), &dir.join("out3"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("forcing.csv") && err.contains("forcing.duration"), "{err}");
}

/// The ridge scene closes its gas mass balance, and its daily bins integrate to the vented mass.
#[test]
fn ridge_scene_balances_mass_and_bins_the_normalised_flux() {
    let out = scratch("ridge");
    let summary = run(&reduced(scene("hydrate-ridge-tides.toml")), &out).unwrap();
    let get = |name: &str| summary.results.iter().find(|(n, _)| n == name).unwrap().1;
    assert!(get("mass_balance_error") < 1e-9, "{}", get("mass_balance_error"));
    let daily: f64 = std::fs::read_to_string(out.join("flux_daily.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse::<f64>().unwrap())
        .sum();
    let vented = daily * 86_400.0 * 1e-4;
    assert!((vented / get("vented_kg_per_m2") - 1.0).abs() < 1e-9, "{vented}");
    let header = std::fs::read_to_string(out.join("flux.csv")).unwrap();
    assert!(header.starts_with("time [s],dt [s],flux / F_source [-]"), "{}", &header[..60]);
}

/// The dry DEM scene starts isotropic (K0 ≈ 1 after consolidation) and K0 falls on loading.
#[test]
fn sediment_scene_records_a_falling_k0_and_vtk_frames() {
    let out = scratch("k0");
    let summary = run(&reduced(scene("sediment-k0.toml")), &out).unwrap();
    let get = |name: &str| summary.results.iter().find(|(n, _)| n == name).unwrap().1;
    assert!((get("k0_start") - 1.0).abs() < 0.03, "{}", get("k0_start"));
    assert!(get("k0_end_of_loading") < get("k0_start") - 0.1, "{}", get("k0_end_of_loading"));
    let pvd = std::fs::read_to_string(out.join("vtk/grains.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 3);
    let csv = std::fs::read_to_string(out.join("k0.csv")).unwrap();
    assert!(csv.lines().skip(1).any(|l| l.starts_with("2,")), "no reloading leg");
}

/// The undrained scene fits a Biot coefficient close to the closed form and recovers the dry
/// curve (V3's test through a scene file).
#[test]
fn undrained_scene_fits_the_biot_coefficient() {
    let out = scratch("biot");
    let summary = run(&scene("undrained-biot.toml"), &out).unwrap();
    let get = |name: &str| summary.results.iter().find(|(n, _)| n == name).unwrap().1;
    let (b, closed) = (get("biot_fitted"), get("biot_closed_form"));
    assert!(b > 0.0 && b <= 1.0 && (b - closed).abs() < 0.05, "{b} vs {closed}");
    assert!(get("dry_curve_recovery_error") < 0.05);
    assert!(get("pore_pressure_end_Pa") > 1e4);
    let csv = std::fs::read_to_string(out.join("biot.csv")).unwrap();
    assert_eq!(csv.lines().next(), Some(seep::dem::BIOT_CSV_COLUMNS));
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/undrained-biot.toml"),
    )
    .unwrap()
    .replace("drainage = \"undrained\"", "drainage = \"undrained\"\nunload = true");
    let path = Path::new("undrained.toml");
    let err = classify(&Scene::from_toml(&text, path).unwrap()).unwrap_err().to_string();
    assert!(err.contains("forcing.unload"), "{err}");
}

#[test]
fn bad_new_sections_name_the_line_and_key_and_missing_keys_are_named() {
    let path = Path::new("ridge.toml");
    let bad_unit = "name = \"x\"\n[forcing]\nkind = \"tides\"\namplitude = \"1 furlong\"\n";
    let err = Scene::from_toml(bad_unit, path).unwrap_err().to_string();
    assert!(
        err.contains("ridge.toml")
            && err.contains("line 4")
            && err.contains("forcing.amplitude")
            && err.contains("furlong"),
        "{err}"
    );
    let typo = "name = \"x\"\n[domain]\ncels = 3\n[forcing]\nkind = \"tides\"\n";
    let err = Scene::from_toml(typo, path).unwrap_err().to_string();
    assert!(
        err.contains("line 3") && err.contains("unknown field `cels`") && err.contains("`cells`"),
        "{err}"
    );
    let dry = "name = \"x\"\n[sediment]\ngrain_radius = \"1 cm\"\n\
               [forcing]\nkind = \"oedometric-compaction\"\nstrain = 0.01\n";
    let err = classify(&Scene::from_toml(dry, path).unwrap()).unwrap_err().to_string();
    assert!(err.contains("sediment.normal_stiffness"), "{err}");
    let both = "name = \"x\"\n[sediment]\nebullition_number = 1.0\ntensile_strength = \"1 kPa\"\n\
                [state]\nwater_depth = \"5 m\"\n[forcing]\nkind = \"hydrostatic-load\"\nduration = \"1 d\"\n";
    let err = classify(&Scene::from_toml(both, path).unwrap()).unwrap_err().to_string();
    assert!(
        err.contains("sediment.ebullition_number") && err.contains("sediment.tensile_strength"),
        "{err}"
    );
}

/// A rerun replaces the previous outputs whole; a directory that is not a previous run is never
/// replaced.
#[test]
fn output_directories_are_replaced_whole_or_left_alone() {
    let out = scratch("rerun");
    run(&reduced(scene("lake-venting.toml")), &out).unwrap();
    run(&reduced(scene("hydrate-ridge-tides.toml")), &out).unwrap();
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "flux.csv",
            "flux.svg",
            "flux_daily.csv",
            "profiles.csv",
            "profiles.svg",
            "run.json",
            "saturation.svg"
        ]
    );
    let foreign = scratch("foreign");
    std::fs::write(foreign.join("notes.txt"), "mine").unwrap();
    let err = run(&scene("hydrate-ridge-tides.toml"), &foreign).unwrap_err().to_string();
    assert!(err.contains("refusing"), "{err}");
    assert_eq!(std::fs::read_to_string(foreign.join("notes.txt")).unwrap(), "mine");
}

/// The viscous scene: Ca* = 0.73 is above the quasi-static limit, so the selector runs viscous
/// drainage (and predicts CF, Ca* < 1); the run breaks through, closes its water balance and
/// lists every invasion.
#[test]
fn the_viscous_scene_runs_drainage() {
    let out = scratch("viscous");
    let summary = run(&scene("viscous-drainage.toml"), &out).unwrap();
    assert_eq!(summary.classification.model, Model::ViscousDrainage);
    assert_eq!(summary.classification.regime, Regime::CapillaryFingering);
    let get = |name: &str| summary.results.iter().find(|(n, _)| n == name).unwrap().1;
    assert!((get("breakthrough") - 1.0).abs() < 0.5);
    assert!(get("water_balance_error") < 1e-9, "{}", get("water_balance_error"));
    let csv = std::fs::read_to_string(out.join("drainage.csv")).unwrap();
    assert!((csv.lines().count() as f64 - 1.0 - get("invaded_pores")).abs() < 0.5);
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
    /// Out-of-range numbers in the new scene kinds are errors from `classify`, never panics.
    #[test]
    fn bad_numbers_in_venting_and_compaction_scenes_are_errors_not_panics(
        n_e in -10.0f64..10.0,
        cells in 0usize..4,
        grains in 0usize..4,
        strain in -1.0f64..1.0,
        k0 in -1.0f64..2.0,
        porosity in -0.5f64..1.5,
    ) {
        let lake = format!(
            "name = \"x\"\n[sediment]\nebullition_number = {n_e:?}\nporosity = {porosity:?}\n\
             [state]\nwater_depth = \"5 m\"\n[domain]\ncells = {cells}\n\
             [forcing]\nkind = \"hydrostatic-load\"\nduration = \"2 d\"\n"
        );
        let ridge = format!(
            "name = \"x\"\n[sediment]\nlateral_stress_ratio = {k0:?}\nporosity = {porosity:?}\n\
             [domain]\ncells = {cells}\n[forcing]\nkind = \"tides\"\n"
        );
        let dem = format!(
            "name = \"x\"\n[sediment]\ngrain_radius = \"1 cm\"\nnormal_stiffness = 1e7\n\
             friction = {porosity:?}\n[domain]\ngrains = {grains}\n\
             [forcing]\nkind = \"oedometric-compaction\"\nstrain = {strain:?}\n"
        );
        for text in [lake, ridge, dem] {
            if let Ok(scene) = Scene::from_toml(&text, Path::new("p.toml")) {
                let _ = classify(&scene);
            }
        }
    }
}

/// The scene in run.json (SI) reads back to the same scene, so a run can be repeated from it.
#[test]
fn the_scene_in_run_json_reads_back_to_the_same_scene() {
    for (name, scene) in example_scenes() {
        let json = serde_json::to_value(&scene).unwrap();
        let back: Scene = serde_json::from_value(json).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(back, scene, "{name}");
    }
}
