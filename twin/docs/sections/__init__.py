"""The sections of the docs, one module per subject; importing a module registers its sections
(:data:`twin.docs.generator.SECTION_MODULES` lists them)."""
