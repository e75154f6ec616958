# One folder per driver (robots, cameras), each listed here with add_subdirectory(<driver>).
# None is in the tree yet.
