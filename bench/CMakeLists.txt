# bench: see its README.md
