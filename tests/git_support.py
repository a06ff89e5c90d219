"""A throwaway git repository in a test's folder (never the project's own history)."""

from __future__ import annotations

import subprocess
from pathlib import Path


def git(repo: Path, *arguments: str) -> str:
    """Run git in `repo` with a fixed identity and no user config; its stdout."""
    env = {"PATH": "/usr/bin:/bin:/usr/local/bin", "HOME": str(repo),
           "GIT_CONFIG_NOSYSTEM": "1", "GIT_CONFIG_GLOBAL": "/dev/null"}
    return subprocess.run(["git", "-C", str(repo), "-c", "user.name=t", "-c",
                           "user.email=t@example.com", "-c", "commit.gpgsign=false",
                           *arguments], check=True, capture_output=True, text=True,
                          env=env, timeout=30).stdout


def commit_files(repo: Path, files: dict[str, str], message: str) -> None:
    """Write the files (relative paths) and commit them."""
    if not (repo / ".git").exists():
        repo.mkdir(parents=True, exist_ok=True)
        git(repo, "init", "-q", "-b", "main")
    for name, text in files.items():
        path = repo / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    git(repo, "add", "-A")
    git(repo, "commit", "-q", "-m", message)
