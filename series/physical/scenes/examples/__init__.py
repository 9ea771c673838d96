"""The scenes shipped with slump: the paper's test cases of §5 (Tables 3 and 4) as TOML
files, package resources found by name (``slump.scene("case1")``, ``slump scene --list``)."""
