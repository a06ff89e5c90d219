"""What changed between two robot descriptions: semantic changes, revisions read from git.

`semantic.compare` pairs the links and joints of two `Description`s (by name, renames by
structure) and lists the fields that differ beyond each quantity's tolerance;
`revision.materialise` writes the files a `REV:path` needs into a private folder;
`record.DiffResult` is what `robodyn diff` computes and its renderers read.
"""
