//! `moit graph`: the files it writes, the same cells for any thread count, sharded or
//! resumed, and its one-line errors with exit code 2 that leave no file behind.

mod common;

use common::{error_line, files_in, moit_in, read, read_csv, stdout};

const WHEEL: &str = "graph rimless-wheel --x theta_dot=0:3.5:70";

#[test]
fn the_wheel_graph_writes_cells_json_dot_and_a_picture() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let summary = stdout(moit_in(d, WHEEL).args([
        "-o", "c.csv", "--graph", "g.json", "--dot", "g.dot", "--png", "c.png",
    ]));
    assert!(
        summary.contains("70 cells (70 evaluated, 0 resumed), 3 nodes, 2 edges"),
        "{summary}"
    );
    let (header, rows) = read_csv(&d.join("c.csv"));
    assert_eq!(
        header,
        [
            "cell",
            "i",
            "theta_dot",
            "image",
            "group",
            "kind",
            "steps",
            "node",
            "label",
            "boundary"
        ]
    );
    assert_eq!(rows.len(), 70);
    assert_eq!(&rows[0][8], "rest");
    assert_eq!(&rows[69][8], "escape");
    let json: serde_json::Value = serde_json::from_str(&read(d, "g.json")).unwrap();
    let labels: Vec<&str> = json["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels, ["roll", "rest", "escape"]);
    let push = json["edges"][0]["min_push_back"].as_f64().unwrap();
    assert!((push - 0.975).abs() <= 0.05, "min_push rest -> roll {push}");
    assert!(read(d, "g.dot").starts_with("graph motion {"));
    assert_eq!(&std::fs::read(d.join("c.png")).unwrap()[..4], b"\x89PNG");
}

#[test]
fn shards_and_threads_give_the_same_cells() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = "graph four-basins --x x=-2:2:12 --y y=-2:2:12 --map time:1";
    moit_in(d, &format!("{base} --threads 1 -o one.csv"))
        .assert()
        .success();
    moit_in(d, &format!("{base} --threads 2 -o two.csv"))
        .assert()
        .success();
    for k in 1..=3 {
        let shard = format!("{base} --images part{k}.img --shard {k}/3");
        let text = stdout(&mut moit_in(d, &shard));
        assert!(
            text.contains(&format!("shard {k}/3: 48 cells evaluated")),
            "{text}"
        );
    }
    let all =
        format!("{base} --images part1.img --images part2.img --images part3.img -o sharded.csv");
    let text = stdout(&mut moit_in(d, &all));
    assert!(
        text.contains("(0 evaluated, 144 resumed), 4 nodes, 4 edges"),
        "{text}"
    );
    assert_eq!(read(d, "one.csv"), read(d, "two.csv"));
    assert_eq!(read(d, "one.csv"), read(d, "sharded.csv"));
}

#[test]
fn an_interrupted_images_file_resumes_without_losing_or_repeating_a_cell() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = "graph four-basins --x x=-2:2:10 --y y=-2:2:10 --map time:1";
    moit_in(d, &format!("{base} --images all.img -o full.csv"))
        .assert()
        .success();
    // Keep the header and 30 rows, then half a row: a kill mid-write.
    let text = read(d, "all.img");
    let lines: Vec<&str> = text.lines().collect();
    let cut = format!("{}\n{}", lines[..32].join("\n"), &lines[32][..2]);
    std::fs::write(d.join("cut.img"), cut).unwrap();
    let out = stdout(&mut moit_in(
        d,
        &format!("{base} --images cut.img -o resumed.csv"),
    ));
    assert!(out.contains("(70 evaluated, 30 resumed)"), "{out}");
    assert_eq!(read(d, "full.csv"), read(d, "resumed.csv"));
    let rows = read(d, "cut.img").lines().count();
    assert_eq!(rows, 102, "header, column names and each cell once");
}

#[test]
fn bad_input_names_the_flag_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (line, needle) in [
        (
            "graph four-basins --x x=2:-2:10 --map time:1",
            "zero or negative width",
        ),
        (
            "graph four-basins --x x=-2:2:1 --map time:1",
            "need at least 2",
        ),
        (
            "graph four-basins --x q=-2:2:10 --map time:1",
            "unknown key",
        ),
        ("graph four-basins --x x=-2:2:10 --map time:0", "--map"),
        (
            "graph four-basins --x x=-2:2:10 --map section",
            "no Poincaré section",
        ),
        (
            "graph four-basins --x x=-2:2:5000 --y y=-2:2:5000 --map time:1",
            "over the budget",
        ),
        (
            "graph rimless-wheel --x theta_dot=0:1:4 --samples 0",
            "--samples",
        ),
        (
            "graph rimless-wheel --x theta_dot=0:1:4 --shard 1/2",
            "--images",
        ),
    ] {
        let (line_out, _) = error_line(&mut moit_in(d, &format!("{line} -o cells.csv")));
        assert!(line_out.contains(needle), "{line}: {line_out}");
    }
    moit_in(
        d,
        "graph four-basins --x x=-2:2:4 --map time:1 --images a.img",
    )
    .assert()
    .success();
    let (other, _) = error_line(&mut moit_in(
        d,
        "graph four-basins --x x=-2:2:5 --map time:1 --images a.img",
    ));
    assert!(other.contains("written for another graph"), "{other}");
    assert_eq!(files_in(d), ["a.img"]);
}

#[test]
fn the_scenario_box_is_the_default_and_a_bad_one_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let text = stdout(&mut moit_in(d, "graph four-basins -o c.csv"));
    assert!(
        text.contains("3600 cells") && text.contains("4 nodes, 4 edges"),
        "{text}"
    );
    let (none, _) = error_line(&mut moit_in(d, "graph duffing"));
    assert!(none.contains("--x") && none.contains("[graph]"), "{none}");
    for (table, needle) in [
        (
            "map = \"time:1\"\naxes = [\"z=-2:2:10\"]",
            "graph.axes[0] z",
        ),
        ("map = \"time:0\"\naxes = [\"x=-2:2:10\"]", "graph.map"),
        (
            "map = \"time:1\"\naxes = [\"x=2:-2:10\"]",
            "zero or negative width",
        ),
        ("map = \"time:1\"\naxes = []", "1 to 3 axes"),
    ] {
        let file = d.join("bad.toml");
        std::fs::write(
            &file,
            format!("model = \"four-basins\"\n[graph]\n{table}\n"),
        )
        .unwrap();
        let (line, _) = error_line(&mut moit_in(d, "graph bad.toml"));
        assert!(line.contains(needle), "{table}: {line}");
    }
}
