#!/usr/bin/env python3
"""One number, one place: the figures README.md and the docs state agree with docs/figures.md.

usage: docs_test.py SOURCE_DIR

docs/figures.md holds a table of figures (id | value | what it is | the command or test that
produces it). Wherever README.md, renders/README.md or a page of docs/ states one of them, the
figure is followed by a marker naming its id, an HTML comment that does not show when the page
is rendered:

    GRM-II converges at 112.9 s<!--fig:grm2.time-->

The checks, one line per problem and exit status 1 if there is any:
  unknown id      a marker names an id the table does not have
  value           the text just before a marker is not the table's value for its id (compared
                  with U+2212 minus read as '-' and any run of white space as one space; 10.12
                  is not 0.12)
  shown output    a figure marked in the paragraph just before a code block of commands and
                  their output (a block with a line beginning `$ `) is not in that output: each
                  number of the value must be there, rounded to as many decimals as the value has
  unused          an id of the table is marked nowhere
  table           a row of the table without id or value, or an id given twice
  marker          an HTML comment that mentions fig but is not a marker as above (a typo)
  asserted        a row names a test (`Suite.Name`) in its last column, but no test source
                  under tests/ has its id as a string literal (the test reads the row with
                  testing::expect_figure, so a change of the code fails there)
"""
import os
import re
import sys

MARKER = re.compile(r'<!--\s*fig:([A-Za-z0-9_.-]+)\s*-->')
COMMENT = re.compile(r'<!--.*?-->', re.S)
NUMBER = re.compile(r'-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?')
TABLE = 'docs/figures.md'


def normal(text):
    return re.sub(r'\s+', ' ', text.replace('\u2212', '-').replace('\u00a0', ' '))


TEST_NAME = re.compile(r'`([A-Z][A-Za-z0-9]*)\.([A-Z][A-Za-z0-9_]*)`')


def read_table(root, problems, tested=None):
    figures = {}
    with open(os.path.join(root, TABLE), encoding='utf-8') as f:
        lines = f.read().splitlines()
    rows = [l for l in lines if l.startswith('|')][2:]  # its one table, after the header and rule
    for row in rows:
        cells = [c.strip() for c in row.strip().strip('|').split('|')]
        ident = cells[0].strip('`') if cells else ''
        value = cells[1] if len(cells) > 1 else ''
        if not ident or not value:
            problems.append(f'table: {TABLE}: a row without id or value: {row}')
        elif ident in figures:
            problems.append(f'table: {TABLE}: {ident} is given twice')
        else:
            figures[ident] = normal(value).strip()
            if tested is not None and len(cells) > 3 and TEST_NAME.search(cells[-1]):
                tested.add(ident)
    return figures


def test_literals(root):
    """the string literals of the C++ tests that read figures (call testing::expect_figure)"""
    found = set()
    for folder, _, names in os.walk(os.path.join(root, 'tests')):
        for name in names:
            if name.endswith('_test.cc'):
                with open(os.path.join(folder, name), encoding='utf-8') as f:
                    text = f.read()
                if 'expect_figure(' in text:
                    found.update(re.findall(r'"([A-Za-z0-9_.-]+)"', text))
    return found


def pages(root):
    yield 'README.md'
    yield 'renders/README.md'
    for name in sorted(os.listdir(os.path.join(root, 'docs'))):
        if name.endswith('.md') and f'docs/{name}' != TABLE:
            yield f'docs/{name}'


def blocks(lines):
    """(first, last) line indices of each code block: fenced, or indented 4 after a blank line."""
    i = 0
    while i < len(lines):
        if lines[i].lstrip().startswith('```'):
            j = i + 1
            while j < len(lines) and not lines[j].lstrip().startswith('```'):
                j += 1
            yield i, j
            i = j + 1
        elif lines[i].startswith('    ') and (i == 0 or not lines[i - 1].strip()):
            j = i
            while j + 1 < len(lines) and (lines[j + 1].startswith('    ') or not lines[j + 1].strip()):
                j += 1
            yield i, j
            i = j + 1
        else:
            i += 1


def decimals(number):
    return len(number.split('.')[1]) if '.' in number and 'e' not in number.lower() else 0


def shown(number, block_numbers):
    want = float(number)
    places = decimals(number)
    return any(round(float(n), places) == round(want, places) for n in block_numbers)


def check_page(path, text, figures, used, problems):
    lines = text.split('\n')
    code = set()
    for first, last in blocks(lines):
        code.update(range(first, last + 1))
        # the paragraph just before the block
        k = first - 1
        while k >= 0 and not lines[k].strip():
            k -= 1
        para = []
        while k >= 0 and lines[k].strip() and k not in code:
            para.insert(0, lines[k])
            k -= 1
        block = lines[first:last + 1]
        if not any(l.lstrip().startswith('$ ') for l in block):
            continue
        block_numbers = NUMBER.findall(normal('\n'.join(block)))
        for ident in MARKER.findall('\n'.join(para)):
            value = figures.get(ident)
            for number in NUMBER.findall(value or ''):
                if not shown(number, block_numbers):
                    problems.append(f'shown output: {path}:{first + 1}: {ident} is {value} but '
                                    f'the block below its paragraph does not show {number}')
    for m in COMMENT.finditer(text):
        if 'fig' in m.group(0) and not MARKER.fullmatch(m.group(0)):
            line_no = text.count('\n', 0, m.start())
            if line_no not in code:
                problems.append(f'marker: {path}:{line_no + 1}: {m.group(0)} is not <!--fig:ID-->')
    for m in MARKER.finditer(text):
        line_no = text.count('\n', 0, m.start())
        if line_no in code:
            continue  # a marker in a code block is text, as a page would show it
        ident = m.group(1)
        used.add(ident)
        if ident not in figures:
            problems.append(f'unknown id: {path}:{line_no + 1}: {ident} is not in {TABLE}')
            continue
        before = normal(MARKER.sub('', text[max(0, m.start() - 300):m.start()])).rstrip()
        head = before[:len(before) - len(figures[ident])]
        if not before.endswith(figures[ident]) or re.search(r'[\d.-]$', head):
            stated = before[-len(figures[ident]) - 12:]
            problems.append(f'value: {path}:{line_no + 1}: {ident} is {figures[ident]} in '
                            f'{TABLE}, here "...{stated}"')


def main(argv):
    if len(argv) != 2:
        print('usage: docs_test.py SOURCE_DIR')
        return 1
    root = argv[1]
    problems = []
    if not os.path.isfile(os.path.join(root, TABLE)):
        print(f'table: {TABLE} is missing under {root}')
        return 1
    tested = set()
    figures = read_table(root, problems, tested)
    literals = test_literals(root)
    for ident in sorted(tested - literals):
        problems.append(f'asserted: {ident} ({TABLE}) names a test, but no test under tests/ '
                        f'reads it (testing::expect_figure)')
    used = set()
    for path in pages(root):
        with open(os.path.join(root, path), encoding='utf-8') as f:
            check_page(path, f.read(), figures, used, problems)
    for ident in sorted(set(figures) - used):
        problems.append(f'unused: {ident} ({TABLE}) is marked nowhere')
    for p in problems:
        print(p)
    if not problems:
        print(f'docs: {len(figures)} figures, each occurrence agrees with {TABLE}')
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
