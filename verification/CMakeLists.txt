# verification: see its README.md
