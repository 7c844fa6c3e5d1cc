"""Configuration files: loading and validation (errors name the file and the field)."""
