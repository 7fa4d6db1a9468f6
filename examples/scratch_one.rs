use std::path::Path;
use std::time::Duration;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let d = Path::new("data/movingai");
    let m = &a[1];
    let s = &a[2];
    let k: usize = a[3].parse().unwrap();
    let sep: f64 = a[4].parse().unwrap();
    let inst = marrt::load_scenario(
        &d.join(m).join(format!("{m}.map")),
        &d.join(m).join(format!("{m}-{s}.scen")),
        k,
        sep,
    )
    .unwrap();
    let ms: u64 = a[6].parse().unwrap();
    let st = marrt::Settings {
        time_limit: Duration::from_millis(ms),
        ..Default::default()
    };
    let p = marrt::Problem::new(inst);
    let r = marrt::solve_by_name(&p, &a[5], &st).unwrap();
    println!(
        "{:?} {:?} {:.1}ms {}",
        r.status,
        r.cost,
        r.time_ms,
        serde_json::to_string(&r.stats).unwrap()
    );
}
