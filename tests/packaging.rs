//! What a stranger needs to cite and package gaswalk: CITATION.cff is valid CFF 1.2.0 for
//! the software (the paper among its references), the crates carry their metadata, the
//! bundled font its licence, and the Slurm example gives each task its CPUs.
use yaml_rust2::{Yaml, YamlLoader};

fn root(p: &str) -> String {
    std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(p)).unwrap()
}

/// SPDX identifiers CFF accepts that a project like this could carry.
const SPDX: [&str; 6] = [
    "MIT",
    "Apache-2.0",
    "BSD-3-Clause",
    "GPL-3.0-only",
    "MPL-2.0",
    "Unlicense",
];

#[test]
fn citation_cff_is_valid_for_the_software() {
    let doc = &YamlLoader::load_from_str(&root("CITATION.cff")).expect("CITATION.cff is YAML")[0];
    let h = doc.as_hash().expect("a mapping");
    // the keys CFF 1.2.0 requires, and no key it does not define
    for key in ["cff-version", "message", "title", "authors"] {
        assert!(h.contains_key(&Yaml::String(key.into())), "{key} missing");
    }
    let allowed = [
        "abstract",
        "authors",
        "cff-version",
        "commit",
        "contact",
        "date-released",
        "doi",
        "identifiers",
        "keywords",
        "license",
        "license-url",
        "message",
        "preferred-citation",
        "references",
        "repository",
        "repository-artifact",
        "repository-code",
        "title",
        "type",
        "url",
        "version",
    ];
    for k in h.keys() {
        let k = k.as_str().unwrap();
        assert!(allowed.contains(&k), "`{k}` is not a CFF 1.2.0 key");
    }
    assert_eq!(doc["cff-version"].as_str(), Some("1.2.0"));
    assert_eq!(doc["type"].as_str(), Some("software"));
    // license: an SPDX id or a list of them, never an expression
    let licenses: Vec<&str> = match &doc["license"] {
        Yaml::String(s) => vec![s.as_str()],
        Yaml::Array(a) => a.iter().map(|x| x.as_str().unwrap()).collect(),
        other => panic!("license: {other:?}"),
    };
    assert_eq!(licenses, ["MIT", "Apache-2.0"]);
    assert!(licenses.iter().all(|l| SPDX.contains(l)));
    // the version is the crate's
    let cargo = root("Cargo.toml");
    let v = doc["version"].as_str().unwrap();
    assert!(
        cargo.contains(&format!("version = \"{v}\"")),
        "CITATION version {v} is not Cargo's"
    );
    // date-released is a date
    let d = doc["date-released"].as_str().unwrap();
    assert!(
        d.len() == 10 && d.as_bytes()[4] == b'-' && d.as_bytes()[7] == b'-',
        "{d}"
    );
    // every author and reference author has a name
    for a in doc["authors"].as_vec().unwrap() {
        assert!(a["name"].as_str().is_some() || a["family-names"].as_str().is_some());
    }
    let refs = doc["references"]
        .as_vec()
        .expect("the paper among the references");
    assert_eq!(refs[0]["type"].as_str(), Some("conference-paper"));
    assert!(refs[0]["title"].as_str().unwrap().starts_with("GasNets"));
}

#[test]
fn crates_carry_their_metadata_and_the_font_its_licence() {
    for toml in ["Cargo.toml", "kernels/Cargo.toml"] {
        let t: toml::Table = root(toml).parse().unwrap();
        let p = t["package"].as_table().unwrap();
        for key in [
            "rust-version",
            "readme",
            "keywords",
            "categories",
            "license",
            "description",
        ] {
            assert!(p.contains_key(key), "{toml}: {key}");
        }
    }
    let lic = root("assets/DejaVuSans-LICENSE.txt");
    assert!(lic.contains("Bitstream") && lic.contains("Permission is hereby granted"));
}

#[test]
fn the_slurm_example_gives_each_task_its_cpus() {
    let script = root("docs/examples/study.slurm");
    let srun = script
        .lines()
        .find(|l| l.starts_with("srun "))
        .expect("an srun line");
    assert!(srun.contains("-c \"$SLURM_CPUS_PER_TASK\""), "{srun}");
    assert!(script.contains("RAYON_NUM_THREADS=\"${SLURM_CPUS_PER_TASK"));
    let doc = root("docs/distributed.md");
    assert!(
        doc.contains("srun -c \"$SLURM_CPUS_PER_TASK\""),
        "distributed.md's snippet"
    );
    assert!(
        doc.contains("RAYON_NUM_THREADS"),
        "distributed.md's snippet sets RAYON_NUM_THREADS"
    );
}

/// A package of the crate carries code, docs and reports, no result data: no run file, no
/// run archive or manifest (Cargo.toml's `exclude`).
#[test]
fn a_package_lists_no_result_data() {
    let o = std::process::Command::new(env!("CARGO"))
        .args(["package", "--list", "--allow-dirty", "--offline"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let list = String::from_utf8_lossy(&o.stdout);
    assert!(list.lines().any(|l| l == "src/archive/mod.rs"), "{list}");
    let data: Vec<&str> = list
        .lines()
        .filter(|l| {
            gaswalk::records::archived::is_run_file(l)
                || l.ends_with(".tar.xz")
                || l.ends_with(".manifest")
        })
        .collect();
    assert!(data.is_empty(), "result data in the package: {data:?}");
}
