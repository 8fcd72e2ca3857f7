//! What each subcommand does with its arguments: read, compute, write through the safe output
//! module, and say what happened.

use lamella::error::CliError;
use lamella::{check, output};
use lamella_core::load::{LoadedWeb, TypeRequest, load_web};
use lamella_core::{WebError, webjson};
use lamella_fabrication::scenario;

use crate::cli::*;
use crate::optimize_report;

/// The template file behind a scenario argument, when it is a file (not a built-in name).
fn input_file(arg: &str) -> Vec<&std::path::Path> {
    let p = std::path::Path::new(arg);
    if p.is_file() { vec![p] } else { Vec::new() }
}

/// Loads a web file; errors name the file.
fn load(path: &std::path::Path, request: TypeRequest) -> Result<LoadedWeb, CliError> {
    load_web(path, request).map_err(|e| match e {
        e @ WebError::Io { .. } => e.into(),
        e => CliError::Input(format!("{}: {e}", path.display())),
    })
}

pub fn run_check(a: CheckArgs) -> Result<(), CliError> {
    if let Some(x) = a.max_residual {
        if !(x.is_finite() && x >= 0.0) {
            return Err(CliError::Input(format!(
                "--max-residual {x} must be a non-negative number"
            )));
        }
    }
    let request = a.types.request()?;
    let loaded = load(&a.web, request)?;
    let outcome = check::check(&loaded, a.max_residual)?;
    if a.json {
        lamella::outln!("{}", outcome.json);
    } else {
        lamella::output::emit_raw(&outcome.text);
    }
    match outcome.failures.is_empty() {
        true => Ok(()),
        false => Err(CliError::Failed(outcome.failures.join("; "))),
    }
}

pub fn run_import(a: ImportArgs) -> Result<(), CliError> {
    let request = a.types.request()?;
    let target = output::FileTarget::prepare(&a.output, a.force.force, &[&a.web])?;
    let loaded = load(&a.web, request)?;
    for w in &loaded.warnings {
        output::say(&format!("warning: {w}"));
    }
    if let Some(d) = &loaded.detection {
        if !d.confident {
            return Err(CliError::Failed(format!(
                "no web type fits {} (best: {} with residual RMS {:.3e}); give --type or \
                 --families",
                a.web.display(),
                d.families.describe(),
                d.score
            )));
        }
    }
    target.write(webjson::to_json(&loaded.web).as_bytes())?;
    let t = loaded.web.web_type().map_or("untyped", |t| t.name());
    lamella::outln!(
        "{}: {} vertices, {} x {} grid, {} ({}) -> {}",
        a.web.display(),
        loaded.web.vertex_count(),
        loaded.web.rows(),
        loaded.web.cols(),
        t,
        loaded.web.families().describe(),
        a.output.display()
    );
    Ok(())
}

pub fn run_web(a: WebArgs) -> Result<(), CliError> {
    let target = output::FileTarget::prepare(&a.output, a.force.force, &input_file(&a.scenario))?;
    let template = scenario::load_template(&a.scenario)?;
    let made = scenario::web_from_template(&template)?;
    let web = made.web;
    if let Some((edits, rep)) = &made.optimized {
        let pts: Vec<_> = web.vertices().map(|(_, _, p)| p).collect();
        let fit = lamella_core::revolution::fit_revolution(&pts);
        lamella::outln!(
            "optimized with {} handles and {} gliding planes: {} iterations, residual {:.2e} -> \
             {:.2e}, largest move {:.3} m, deviation from the nearest surface of revolution \
             {:.3} m",
            edits.handles.len(),
            edits.planes.len(),
            rep.iterations,
            rep.residual_initial,
            rep.residual_final,
            rep.max_move_m,
            fit.max_deviation_m
        );
    }
    target.write(webjson::to_json(&web).as_bytes())?;
    let fam_count = |f| web.polylines(f).iter().filter(|l| l.len() >= 2).count();
    lamella::outln!(
        "{}: {} vertices on a {} x {} grid, lamellas u {} / v {} / anti {}, mean edge {:.3} m -> {}",
        template.scenario.name,
        web.vertex_count(),
        web.rows(),
        web.cols(),
        fam_count(lamella_core::Family::U),
        fam_count(lamella_core::Family::V),
        fam_count(lamella_core::Family::Anti),
        web.mean_edge_length(),
        a.output.display()
    );
    Ok(())
}

pub fn run_optimize(a: OptimizeArgs) -> Result<(), CliError> {
    use lamella_core::optimize::{Edits, OptimizeOptions, optimize};
    if a.iterations == 0 {
        return Err(CliError::Input("--iterations must be at least 1".into()));
    }
    if a.max_move.is_some_and(|x| !(x >= 0.0)) {
        return Err(CliError::Input("--max-move must be a number >= 0".into()));
    }
    let request = a.types.request()?;
    let mut inputs = vec![a.web.as_path()];
    inputs.extend(a.edit.as_deref());
    let target = output::FileTarget::prepare(&a.output, a.force.force, &inputs)?;
    let base = if a.free {
        OptimizeOptions::default()
    } else {
        OptimizeOptions::near_input()
    };
    let mut opts = base;
    opts.max_iterations = a.iterations;
    opts.keep_boundary_planes = opts.keep_boundary_planes && !a.free_boundary;
    let (start, choice) = optimize_report::start_web(&a.web, request, &opts)?;
    let edits = match &a.edit {
        None => Edits::default(),
        Some(path) => {
            let origin = path.display().to_string();
            let bytes = lamella_core::load::read_input(path)?;
            let text = lamella_core::load::toml_text(&bytes, &origin).map_err(CliError::Input)?;
            let base = path.parent().unwrap_or(std::path::Path::new("."));
            lamella_core::edit::EditSpec::from_toml(&text, &origin)?.resolve(&start, base)?
        }
    };
    let (web, rep) = optimize(&start, &edits, &opts).map_err(|e| {
        let picked = choice.as_ref().map(|c| format!(" (families picked: {c})"));
        CliError::Input(format!(
            "{}: {e}{}",
            a.web.display(),
            picked.unwrap_or_default()
        ))
    })?;
    target.write(webjson::to_json(&web).as_bytes())?;
    if a.json {
        lamella::outln!("{}", optimize_report::json(&rep, &web, choice.as_deref()));
    } else {
        optimize_report::print_text(&rep, choice.as_deref(), &a.output);
    }
    optimize_report::check_limits(&rep, a.max_residual, a.max_move)
}

pub fn run_refine(a: RefineArgs) -> Result<(), CliError> {
    use lamella_core::optimize::{Edits, OptimizeOptions, optimize};
    let path = std::path::Path::new(&a.web);
    let target = output::FileTarget::prepare(&a.output, a.force.force, &input_file(&a.web))?;
    let web = if path.is_file() && path.extension().and_then(|e| e.to_str()) != Some("toml") {
        load(path, a.types.request()?)?.web
    } else {
        let t = scenario::load_template(&a.web)?;
        if t.lamellas.g.shifted && !a.through_nodes {
            // The web the scenario's strips come from (boundary glides, surrounding web).
            let start = std::time::Instant::now();
            let coarse = scenario::web_from_template(&t)?.web;
            let out = lamella_fabrication::pipeline::strip_web(&t)?.web;
            let before = lamella_core::residual::residuals(&coarse, &coarse.families())?;
            let after = lamella_core::residual::residuals(&out, &out.families())?;
            target.write(webjson::to_json(&out).as_bytes())?;
            lamella::outln!(
                "{}: {} -> {} vertices (geodesics shifted to the A-edge midpoints, as the \
                 build refines it), residual {:.3e} -> {:.3e} in {:.2} s -> {}",
                a.web,
                coarse.vertex_count(),
                out.vertex_count(),
                before.max_residual(),
                after.max_residual(),
                start.elapsed().as_secs_f64(),
                a.output.display()
            );
            return Ok(());
        }
        scenario::web_from_template(&t)?.web
    };
    let refined = lamella_core::refine::subdivide(&web, !a.through_nodes)
        .map_err(|e| CliError::Input(format!("{}: {e}", a.web)))?;
    let (out, rep) = optimize(&refined, &Edits::default(), &OptimizeOptions::default())
        .map_err(|e| CliError::Input(format!("{}: {e}", a.web)))?;
    target.write(webjson::to_json(&out).as_bytes())?;
    lamella::outln!(
        "{}: {} -> {} vertices (geodesics {}), residual {:.3e} -> {:.3e} in {} iterations, \
         largest move {:.4} m -> {}",
        a.web,
        web.vertex_count(),
        out.vertex_count(),
        if a.through_nodes {
            "through the nodes"
        } else {
            "shifted to the A-edge midpoints"
        },
        rep.residual_initial,
        rep.residual_final,
        rep.iterations,
        rep.max_move_m,
        a.output.display()
    );
    Ok(())
}

pub fn run_strips(a: StripsArgs) -> Result<(), CliError> {
    use lamella_core::strips::StripOptions;
    use lamella_fabrication::pipeline::{strip_web, strips_and_slats};
    let start = std::time::Instant::now();
    let path = std::path::Path::new(&a.web);
    let target = output::FolderTarget::prepare(&a.output, a.force.force, &input_file(&a.web))?;
    let (web, template) =
        if path.is_file() && path.extension().and_then(|e| e.to_str()) != Some("toml") {
            (load(path, a.types.request()?)?.web.into(), None)
        } else {
            let t = scenario::load_template(&a.web)?;
            (strip_web(&t)?, Some(t))
        };
    let web_s = start.elapsed().as_secs_f64();
    let t1 = std::time::Instant::now();
    let set = strips_and_slats(&web, template.as_ref(), &StripOptions::default())
        .map_err(|e| CliError::Input(format!("{}: {e}", a.web)))?;
    let strips_s = t1.elapsed().as_secs_f64();
    let mut files = std::collections::BTreeMap::new();
    files.insert(
        "strips.json".to_string(),
        lamella_exporters::stripjson::strips_json(&set).into_bytes(),
    );
    files.insert(
        "slats.json".to_string(),
        lamella_exporters::stripjson::slats_json(&set).into_bytes(),
    );
    lamella::build::add_manifest(&mut files, "strips", &a.web);
    target.write(&files)?;
    let worst_dev = set
        .strips
        .iter()
        .flat_map(|s| s.boundaries.iter().map(|b| b.max_deviation_m))
        .fold(0.0, f64::max);
    let warnings: usize = set.strips.iter().map(|s| s.warnings.len()).sum();
    lamella::outln!(
        "{}: {} strips, {} slats from {} vertices; worst boundary deviation {:.5} mm; {} \
         warnings; web {:.2} s, strips and slats {:.3} s -> {}",
        a.web,
        set.strips.len(),
        set.slats.len(),
        web.web.vertex_count(),
        worst_dev * 1e3,
        warnings,
        web_s,
        strips_s,
        a.output.display()
    );
    Ok(())
}

pub fn run_build(a: BuildArgs) -> Result<(), CliError> {
    let start = std::time::Instant::now();
    lamella::build::check_only(&a.only)?;
    let project = match (&a.scenario, &a.web) {
        (Some(arg), _) => lamella::project::load(arg)?,
        (None, Some(web)) => lamella::project::from_web_flags(&lamella::project::WebFlags {
            web: web.clone(),
            system: a.system.clone().unwrap_or_default(),
            units: a.units.clone(),
            families: a.families.clone(),
            scale: a.scale,
            up: a.up.clone(),
            max_residual: a.max_residual,
            polish: a.polish,
        })?,
        (None, None) => {
            return Err(CliError::Input(
                "build: name a scenario or project, or give --web FILE --system NAME".into(),
            ));
        }
    };
    let inputs: Vec<&std::path::Path> = project.inputs.iter().map(|p| p.as_path()).collect();
    let target = output::FolderTarget::prepare(&a.output, a.force.force, &inputs)?;
    let label = a.scenario.clone().unwrap_or_else(|| project.origin.clone());
    let built = lamella::build::build_template(
        &project.origin,
        &project.text,
        project.template,
        &a.only,
        a.quiet,
    )?;
    target.write(&built.files)?;
    let r = &built.report;
    lamella::outln!(
        "{}: {} strips, {} slats, {} part types ({} pieces), {} sheets at {:.1} % utilization \
         ({:.1} % of the sheet-count bound), worst boundary deviation {:.4} mm, {} warnings, {} \
         files in {:.2} s -> {}",
        label,
        r.strips,
        r.slats,
        r.part_types,
        r.parts,
        r.sheets,
        100.0 * r.utilization,
        100.0 * r.lower_bound_ratio,
        r.worst_boundary_mm,
        r.warnings.len(),
        r.files.len(),
        start.elapsed().as_secs_f64(),
        a.output.display()
    );
    if a.deny_warnings && !r.warnings.is_empty() {
        return Err(CliError::Failed(format!(
            "{} warnings (--deny-warnings); the first: {}",
            r.warnings.len(),
            r.warnings[0]
        )));
    }
    Ok(())
}

pub fn run_systems(a: SystemsArgs) -> Result<(), CliError> {
    let systems = lamella_fabrication::system::builtin_systems();
    if a.json {
        let list: Vec<serde_json::Value> = systems
            .iter()
            .map(|s| {
                serde_json::json!({
                    "name": s.name,
                    "title": s.title,
                    "web_types": s.web_types.iter().map(|t| t.name()).collect::<Vec<_>>(),
                })
            })
            .collect();
        let text = serde_json::to_string_pretty(&list)
            .map_err(|e| CliError::Failed(format!("systems: {e}")))?;
        lamella::outln!("{text}");
        return Ok(());
    }
    for s in &systems {
        lamella::outln!("{:<24} {:<16} {}", s.name, s.types_list(), s.title);
        if !s.description.is_empty() {
            lamella::outln!("{:<24} {}", "", s.description);
        }
    }
    Ok(())
}
