"""`robodyn check`: one module per family of rules, each yielding Findings."""

from robodyn.checks.options import CheckOptions
from robodyn.checks.rules import RULES, Rule
from robodyn.checks.runner import check_file, check_paths, find_urdfs

__all__ = ["RULES", "CheckOptions", "Rule", "check_file", "check_paths", "find_urdfs"]
