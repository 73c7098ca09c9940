#[test]
fn print() {
    for s in ["8.2.1", "8.2.2"] {
        let e = moit::experiments::run(s).unwrap();
        for r in &e.rows {
            eprintln!("{s} | {} | {} | {} | {}", r.quantity, r.moit, r.reference, r.agrees);
        }
    }
    if std::env::var("MOIT_CSV").is_ok() {
        std::fs::write("/tmp/cycles.csv", moit::experiments::normalised_cycles_csv().unwrap()).unwrap();
    }
}
