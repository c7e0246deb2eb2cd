//! docs/model.md stays true to the code where the code can say it: the gene table.
#[test]
fn the_gene_table_of_the_docs_is_the_codes() {
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/model.md")).unwrap();
    let table = gaswalk::genome::types::gene_table_markdown();
    if std::env::var_os("GASWALK_PRINT_GENE_TABLE").is_some() {
        println!("{table}");
    }
    assert!(
        doc.contains(&table),
        "docs/model.md section 3 must hold, verbatim:\n{table}"
    );
}
