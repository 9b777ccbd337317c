# pre-commit hooks of gaitlab, for a repository of gaits (docs/ci.md). Each runs `gaitlab check` on the
# phase files a commit changes (under a gaits/ folder by default; set `files:` in your
# .pre-commit-config.yaml to match yours) and refuses the commit when a check fails (exit 1) or a file
# is refused (exit 2, with file:line:column).
- id: gaitlab-check
  name: gaitlab check
  description: every kinematic and dynamic check of gaitlab on the changed phase files (installs gaitlab in pre-commit's own environment)
  entry: gaitlab check --no-progress
  language: python
  files: (^|/)gaits/.*\.ya?ml$
- id: gaitlab-check-installed
  name: gaitlab check (installed gaitlab)
  description: the same with the gaitlab already on PATH (your project's virtual environment)
  entry: gaitlab check --no-progress
  language: system
  files: (^|/)gaits/.*\.ya?ml$
- id: gaitlab-check-simulate
  name: gaitlab check --simulate (installed gaitlab)
  description: the checks and a MuJoCo playback of every changed phase file (no fall, displacement within 5 %)
  entry: gaitlab check --simulate --no-progress
  language: system
  files: (^|/)gaits/.*\.ya?ml$
