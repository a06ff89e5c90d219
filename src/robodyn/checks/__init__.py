"""`robodyn check`: one module per family of rules, each yielding Findings.

`runner.check_paths` runs them; `rules.RULES` lists them; `options.CheckOptions`
holds a run's settings; `config.load_config` reads `[tool.robodyn]`.
"""
