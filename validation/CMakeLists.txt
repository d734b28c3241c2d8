# validation: see its README.md
