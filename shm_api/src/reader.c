/* placeholder: filled in by the foundation work */
typedef int proprio_shm_placeholder_reader;
