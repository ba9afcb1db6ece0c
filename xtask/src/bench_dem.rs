//! `cargo xtask bench-dem`: the DEM settling benchmark of issue #6 and `../shared/peers/dem`,
//! with LAMMPS (the peer, `gran/hooke/history`) on the same grains in the same run when `lmp` is
//! installed: 1,000 grains settled from a random packing to static, then that bed tiled to
//! 10,000 and 100,000 grains and run for a fixed number of steps, on 1 and 2 workers (rayon
//! threads / MPI ranks). Writes `target/bench/dem.md` and `dem.json`.

use seep::core::write_atomically;
use seep::dem::{Assembly, SettlingProblem, StaticCriterion, settle};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// What to run, from the command line.
#[derive(Debug)]
struct Options {
    /// Dense-bed sizes, multiples of the settled bed's 1,000 grains.
    sizes: Vec<usize>,
    /// Steps of each dense-bed run.
    steps: u64,
    threads: Vec<usize>,
    repeat: usize,
    lammps: bool,
    deck: PathBuf,
    out: PathBuf,
}

const USAGE: &str = "usage: cargo xtask bench-dem [--sizes 10000,100000] [--steps 1000] \
                     [--threads 1,2] [--repeat 3] [--no-lammps] [--deck in.settle.lmp] [--out DIR]";

/// Grains of the settled bed that the dense beds are tiled from.
const BASE: usize = 1_000;

/// One timed run.
#[derive(Debug, Clone, Serialize)]
struct Timing {
    case: String,
    code: String,
    grains: usize,
    workers: usize,
    repetition: usize,
    steps: u64,
    seconds: f64,
    particle_steps_per_second: f64,
}

/// Median of the throughputs of `code` on `workers` at `grains`.
fn median_throughput(
    t: &[Timing],
    case: &str,
    code: &str,
    grains: usize,
    workers: usize,
) -> Option<f64> {
    let mut v: Vec<f64> = t
        .iter()
        .filter(|t| t.case == case && t.code == code && t.grains == grains && t.workers == workers)
        .map(|t| t.particle_steps_per_second)
        .collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(v[v.len() / 2])
}

fn parse_list<T: std::str::FromStr>(flag: &str, value: Option<String>) -> Result<Vec<T>, String> {
    let value = value.ok_or(format!("{flag} needs a value"))?;
    value
        .split(',')
        .map(|s| s.trim().parse().map_err(|_| format!("{flag}: `{s}` is not a valid number")))
        .collect()
}

fn parse(args: &[String], root: &Path) -> Result<Options, String> {
    let mut o = Options {
        sizes: vec![10_000, 100_000],
        steps: 1_000,
        threads: vec![1, 2],
        repeat: 3,
        lammps: true,
        deck: root.join("../shared/peers/dem/in.settle.lmp"),
        out: root.join("target/bench"),
    };
    let mut it = args.iter().cloned();
    while let Some(flag) = it.next() {
        match flag.as_str() {
            "--sizes" => o.sizes = parse_list(&flag, it.next())?,
            "--threads" => o.threads = parse_list(&flag, it.next())?,
            "--steps" => o.steps = parse_list::<u64>(&flag, it.next())?[0],
            "--repeat" => o.repeat = parse_list::<usize>(&flag, it.next())?[0],
            "--no-lammps" => o.lammps = false,
            "--deck" => o.deck = it.next().ok_or("--deck needs a path")?.into(),
            "--out" => o.out = it.next().ok_or("--out needs a directory")?.into(),
            _ => return Err(format!("unknown argument `{flag}`\n{USAGE}")),
        }
    }
    if let Some(n) = o.sizes.iter().find(|&&n| n == 0 || n % BASE != 0) {
        return Err(format!("--sizes: {n} is not a positive multiple of {BASE}\n{USAGE}"));
    }
    if o.threads.contains(&0) || o.steps == 0 || o.repeat == 0 {
        return Err(format!("threads ≥ 1, steps ≥ 1 and repeat ≥ 1 are required\n{USAGE}"));
    }
    Ok(o)
}

/// Runs `a` on `workers` rayon threads: `Some(steps)` steps, or to the peer's static criterion;
/// (steps taken, seconds).
fn time_seep(a: &mut Assembly, steps: Option<u64>, workers: usize) -> Result<(u64, f64), String> {
    let pool =
        rayon::ThreadPoolBuilder::new().num_threads(workers).build().map_err(|e| e.to_string())?;
    let start = Instant::now();
    let taken = pool
        .install(|| match steps {
            Some(s) => a.run(s).map(|r| r.steps),
            None => settle(a, StaticCriterion::PEER).map(|s| s.steps),
        })
        .map_err(|e| e.to_string())?;
    Ok((taken, start.elapsed().as_secs_f64()))
}

/// Runs the peer deck on `ranks` MPI ranks, `Some(steps)` steps or to its static criterion;
/// (steps, loop time) as LAMMPS reports them.
fn time_lammps(
    data: &Path,
    deck: &Path,
    steps: Option<u64>,
    ranks: usize,
) -> Result<(u64, f64), String> {
    let mut cmd = if ranks == 1 {
        Command::new("lmp")
    } else {
        let mut c = Command::new("mpirun");
        c.args(["--allow-run-as-root", "--oversubscribe", "-np", &ranks.to_string(), "lmp"]);
        c.args(["-var", "px", &ranks.to_string(), "-var", "py", "1"]);
        c
    };
    cmd.arg("-in").arg(deck).arg("-var").arg("data").arg(data);
    cmd.args(["-var", "tag", "bench", "-var", "final", "0", "-log", "none"]);
    if let Some(steps) = steps {
        cmd.args(["-var", "maxsteps", &steps.to_string(), "-var", "minsteps", "1000000000"]);
    }
    cmd.current_dir(data.parent().unwrap_or(Path::new(".")));
    let out = cmd.output().map_err(|e| format!("running LAMMPS: {e}"))?;
    let text = String::from_utf8_lossy(&out.stdout);
    // "Loop time of 1.234 on 1 procs for 2000 steps with 1000 atoms"
    text.lines()
        .find_map(|l| l.strip_prefix("Loop time of "))
        .and_then(|rest| {
            let w: Vec<&str> = rest.split_whitespace().collect();
            Some((w.get(5)?.parse().ok()?, w.first()?.parse().ok()?))
        })
        .ok_or_else(|| format!("LAMMPS printed no loop time (status {}): {text}", out.status))
}

fn lammps_available(deck: &Path) -> Result<(), String> {
    if !deck.is_file() {
        return Err(format!("peer deck {} not found (--deck)", deck.display()));
    }
    match Command::new("lmp").arg("-h").output() {
        Ok(o) if o.status.success() => Ok(()),
        _ => Err("`lmp` not on PATH (Debian: apt-get install lammps openmpi-bin)".into()),
    }
}

/// The 1-, 5- and 15-minute load averages from `/proc/loadavg` ("unknown" elsewhere).
fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|| "unknown".into())
}

fn report(o: &Options, timings: &[Timing], lammps_note: &str, load: [&str; 2]) -> String {
    let mut s = format!(
        "# DEM settling benchmark\n\nThe peer problem (`../shared/peers/dem`): radii uniform in \
         [1, 5/3] cm, k_n = k_s = 1e7 N/m, μ̄ = 0.5, dashpots 2000/1000 s⁻¹, δt = 0.15 τ. \
         *settle*: {BASE} grains from a random packing (solid fraction 0.4, seed 12345) to the \
         peer's static criterion, each code from the same packing; *dense*: seep's settled bed \
         tiled side by side, both codes from the same grains, {} steps. Medians of {} \
         interleaved repetitions, in particle-steps per second. {lammps_note} Load average \
         (1, 5, 15 min) {} at the start and {} at the end.\n\n\
         | case | N | code | workers | steps | particle-steps/s | speed-up | seep / LAMMPS |\n\
         |---|---|---|---|---|---|---|---|\n",
        o.steps, o.repeat, load[0], load[1]
    );
    let mut rows: Vec<(&str, usize)> = vec![("settle", BASE)];
    rows.extend(o.sizes.iter().map(|&n| ("dense", n)));
    for (case, n) in rows {
        for code in ["seep", "lammps"] {
            let one = median_throughput(timings, case, code, n, 1);
            for &w in &o.threads {
                let Some(m) = median_throughput(timings, case, code, n, w) else { continue };
                let steps = timings
                    .iter()
                    .find(|t| t.case == case && t.code == code && t.grains == n && t.workers == w)
                    .map_or(0, |t| t.steps);
                let speedup = one.map_or("—".into(), |b| format!("{:.2}", m / b));
                let ratio = match (code, median_throughput(timings, case, "lammps", n, w)) {
                    ("seep", Some(l)) => format!("{:.2}", m / l),
                    _ => "—".into(),
                };
                s.push_str(&format!(
                    "| {case} | {n} | {code} | {w} | {steps} | {m:.3e} | {speedup} | {ratio} |\n"
                ));
            }
        }
    }
    s.push_str(
        "\nseep runs below 4,096 grains on the calling thread (rayon's wake-up costs more than \
         it saves), so the settling case is timed on one worker. The machine is shared: compare \
         the ratios within one run, not single figures across runs.\n",
    );
    s
}

/// Appends one timing and prints it.
fn record(
    timings: &mut Vec<Timing>,
    case: &str,
    code: &str,
    n: usize,
    w: usize,
    rep: usize,
    run: (u64, f64),
) {
    let (steps, seconds) = run;
    let rate = n as f64 * steps as f64 / seconds;
    println!(
        "{case:<6} N = {n:>6}  {code:<6} {w} worker(s)  rep {rep}: {steps} steps, {rate:.3e} particle-steps/s"
    );
    timings.push(Timing {
        case: case.into(),
        code: code.into(),
        grains: n,
        workers: w,
        repetition: rep,
        steps,
        seconds,
        particle_steps_per_second: rate,
    });
}

/// Writes `text` to `path` atomically.
fn write(path: &Path, text: &str) -> Result<(), String> {
    write_atomically(path, text.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))
}

/// Entry point of `cargo xtask bench-dem`.
pub fn main(args: &[String], root: &Path) -> Result<(), String> {
    let o = parse(args, root)?;
    let load_start = load_average();
    let lammps = if o.lammps { lammps_available(&o.deck) } else { Err("--no-lammps".into()) };
    let lammps_note = match &lammps {
        Ok(()) => {
            "LAMMPS: Debian's `lmp`, peer deck `in.settle.lmp`, on 1 process and on MPI ranks \
                   as the seep thread counts."
                .to_string()
        }
        Err(why) => format!("LAMMPS not run: {why}."),
    };
    // Absolute, since LAMMPS runs with the work folder as its current directory.
    let work = std::path::absolute(o.out.join("dem-work")).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&work).map_err(|e| format!("{}: {e}", work.display()))?;
    let mut timings = vec![];
    // Settle the base bed from its random packing.
    let base = SettlingProblem { count: BASE, seed: 12345 };
    let (x, r) = base.placement().place().map_err(|e| e.to_string())?;
    let [width, fill] = base.box_size();
    let init = work.join(format!("init_N{BASE}.data"));
    write(&init, &SettlingProblem::lammps_data(&x, &r, width, 1.5 * fill + 0.1))?;
    let mut settled = None;
    for rep in 0..o.repeat {
        let mut a = SettlingProblem::assembly_of(&x, &r, width, 0.15).map_err(|e| e.to_string())?;
        record(&mut timings, "settle", "seep", BASE, 1, rep, time_seep(&mut a, None, 1)?);
        if lammps.is_ok() {
            let run = time_lammps(&init, &o.deck, None, 1)?;
            record(&mut timings, "settle", "lammps", BASE, 1, rep, run);
        }
        settled = Some(a);
    }
    let settled = settled.ok_or("--repeat must be at least 1")?;
    let g = settled.grains();
    let bed_x: Vec<[f64; 2]> = (0..g.len()).map(|k| g.position(k)).collect();
    let bed_r: Vec<f64> = (0..g.len()).map(|k| g.radius(k)).collect();
    let top = (0..g.len()).map(|k| g.position(k)[1] + g.radius(k)).fold(0.0, f64::max);
    for &n in &o.sizes {
        let (xs, rs, w_n) = SettlingProblem::tiled(&bed_x, &bed_r, width, n / BASE);
        let data = work.join(format!("dense_N{n}.data"));
        write(&data, &SettlingProblem::lammps_data(&xs, &rs, w_n, 1.5 * top + 0.1))?;
        for rep in 0..o.repeat {
            for &w in &o.threads {
                let mut a =
                    SettlingProblem::assembly_of(&xs, &rs, w_n, 0.15).map_err(|e| e.to_string())?;
                record(
                    &mut timings,
                    "dense",
                    "seep",
                    n,
                    w,
                    rep,
                    time_seep(&mut a, Some(o.steps), w)?,
                );
                if lammps.is_ok() {
                    let run = time_lammps(&data, &o.deck, Some(o.steps), w)?;
                    record(&mut timings, "dense", "lammps", n, w, rep, run);
                }
            }
        }
    }
    let md = report(&o, &timings, &lammps_note, [&load_start, &load_average()]);
    let json = serde_json::to_string_pretty(&timings).map_err(|e| e.to_string())?;
    write(&o.out.join("dem.md"), &md)?;
    write(&o.out.join("dem.json"), &json)?;
    print!("{md}");
    println!("written: {}", o.out.join("dem.md").display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_arguments_are_errors_that_say_what_is_wrong() {
        let root = Path::new("/tmp");
        let a = |s: &[&str]| parse(&s.iter().map(|s| s.to_string()).collect::<Vec<_>>(), root);
        assert!(a(&["--sizes", "10,x"]).unwrap_err().contains("`x`"));
        assert!(a(&["--sizes", "1500"]).unwrap_err().contains("multiple of 1000"));
        assert!(a(&["--threads", "0"]).is_err());
        assert!(a(&["--frobnicate"]).unwrap_err().contains("unknown argument"));
        let o = a(&["--sizes", "2000", "--steps", "10", "--no-lammps"]).unwrap();
        assert_eq!((o.sizes, o.steps, o.lammps), (vec![2000], 10, false));
    }

    #[test]
    fn median_picks_the_middle_repetition() {
        let t = |rate| Timing {
            case: "dense".into(),
            code: "seep".into(),
            grains: 10,
            workers: 1,
            repetition: 0,
            steps: 1,
            seconds: 1.0,
            particle_steps_per_second: rate,
        };
        let v = [t(3.0), t(1.0), t(2.0)];
        assert_eq!(median_throughput(&v, "dense", "seep", 10, 1), Some(2.0));
        assert_eq!(median_throughput(&v, "dense", "lammps", 10, 1), None);
    }
}
