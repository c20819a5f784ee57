#!/usr/bin/env python3
"""The test suite leaves nothing in the source tree: every test writes only under its own
temporary folder (tests/support/temp_dir.h, pytest's tmp_path).

usage: tree_check.py snapshot SOURCE_DIR LIST   the files of the tree now, into LIST
       tree_check.py check SOURCE_DIR LIST      exit 1, naming them, if files were added since

The tree is every file under SOURCE_DIR but .git/ and build trees (a top-level folder whose
name starts with "build"). ctest runs the snapshot before every other test and the check after
them all (the fixture source_tree in tests/CMakeLists.txt).
"""
import os
import sys


def files(root):
    out = set()
    for folder, dirs, names in os.walk(root):
        rel = os.path.relpath(folder, root)
        if rel == '.':
            dirs[:] = [d for d in dirs if d != '.git' and not d.startswith('build')]
        for n in names:
            out.add(os.path.normpath(os.path.join(rel, n)))
    return out


def main():
    mode, root, listing = sys.argv[1:4]
    if mode == 'snapshot':
        with open(listing, 'w', encoding='utf-8') as f:
            f.write('\n'.join(sorted(files(root))))
        return 0
    with open(listing, encoding='utf-8') as f:
        before = set(f.read().split('\n'))
    added = sorted(files(root) - before)
    for path in added:
        print(f'tree: the tests left {path} in the source tree')
    print(f'tree: {len(added)} file(s) added')
    return 1 if added else 0


if __name__ == '__main__':
    sys.exit(main())
