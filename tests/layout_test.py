#!/usr/bin/env python3
"""The house rules of gymsim's source tree, checked on the code itself.

usage: layout_test.py SOURCE_DIR FOLDER... (the plugins/ folders in their include order,
lowest first, as plugins/CMakeLists.txt lists them in GYMSIM_PLUGIN_FOLDERS)

Each check prints one line per violation and the script exits 1 if there is any:
  include-order   a file includes a header of a later plugins/ folder, of tools/, python/ or of
                  tests/ (tools/ and python/, the two front ends, may use neither tests/ nor
                  each other: both read the library's command texts, plugins/base/command_doc.h)
                  (controllers/ may include only controllers/ and no MuJoCo header; include/, the
                  installed headers, only include/ and system headers)
  include-cycle   files that include each other in a loop
  no-flags        a library file (plugins/, controllers/) names a command-line flag
  function-size   a C++ function of plugins/, controllers/, tools/ or python/ over 80 lines
  comments        a comment of plugins/, controllers/, tools/ or python/ that refers outside the
                  repository (DESIGN.md, an issue number), or the other doc-comment style (///)
  controller      a controller (a folder of plugins/control/) named by more than
                  MAX_CONTROLLER_FILES files of the library and its front ends outside its own
                  (its folder, controllers/<name>*): a controller is its folder plus one line
                  in plugins/control/registry.cc. Each controller's list is printed.
"""
import os
import re
import sys

MAX_FUNCTION_LINES = 80
MAX_CONTROLLER_FILES = 4
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)
FLAG = re.compile(r'"[^"\n]*(?<![\w-])--[a-z][a-z0-9-]*')  # in a string
FLAG_WORD = re.compile(r'(?<![\w-])--[a-z][a-z0-9-]*')    # in a comment
OUTSIDE = re.compile(r'DESIGN\.md|[Ii]ssue [0-9]+')


def sources(root, top):
    for folder, _, files in os.walk(os.path.join(root, top)):
        for f in sorted(files):
            if f.endswith(('.h', '.cc')):
                path = os.path.join(folder, f)
                yield os.path.relpath(path, root)


def read(root, path):
    with open(os.path.join(root, path), encoding='utf-8') as f:
        return f.read()


def place(path, order):
    """('controllers', -1), ('plugins', i) for plugins/<order[i]>/, ('tools', ..), ('tests', ..)."""
    parts = path.split('/')
    if parts[0] == 'plugins':
        return 'plugins', order.index(parts[1]) if len(parts) > 2 and parts[1] in order else None
    return parts[0], None


def check_includes(root, order, files, problems):
    graph = {}
    for path in files:
        text = read(root, path)
        kind, rank = place(path, order)
        graph[path] = []
        for bracket, name in INCLUDE.findall(text):
            if bracket == '<':
                if kind == 'controllers' and (name.startswith('mujoco') or name.startswith('mj')):
                    problems.append(f'include-order: {path} includes <{name}> (controllers/ is Eigen only)')
                continue
            graph[path].append(name)
            target, target_rank = place(name, order)
            if kind == 'include' and target != 'gymsim':
                problems.append(f'include-order: {path} includes {name} (the public headers, include/, '
                                f'use only their own and system headers)')
            elif kind == 'plugins' and rank is None:
                problems.append(f'include-order: {path} is in no plugins/ folder of the order')
            elif target == 'plugins' and target_rank is None:
                problems.append(f'include-order: {path} includes {name}, in no plugins/ folder of the order')
            elif kind == 'controllers' and target != 'controllers':
                problems.append(f'include-order: {path} includes {name} (controllers/ may include only controllers/)')
            elif kind == 'plugins' and target in ('tools', 'python', 'tests'):
                problems.append(f'include-order: {path} includes {name} (the library may not use {target}/)')
            elif kind == 'plugins' and target == 'plugins' and target_rank > rank:
                problems.append(f'include-order: {path} includes {name}: {order[target_rank]}/ comes after '
                                f'{order[rank]}/ in the order')
            elif kind == 'tools' and target in ('tests', 'python'):
                problems.append(f'include-order: {path} includes {name} (tools/ may not use {target}/)')
            elif kind == 'python' and target in ('tests', 'tools'):
                problems.append(f'include-order: {path} includes {name} (python/ may not use {target}/)')
    return graph


def check_cycles(graph, problems):
    state = {}  # 1: on the path, 2: done

    def visit(node, path):
        state[node] = 1
        for nxt in graph.get(node, []):
            if nxt not in graph:
                continue
            if state.get(nxt) == 1:
                loop = path[path.index(nxt):] + [nxt]
                problems.append('include-cycle: ' + ' -> '.join(loop))
            elif nxt not in state:
                visit(nxt, path + [nxt])
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            visit(node, [node])


def strip_code(text):
    """The text with comments, strings and characters blanked (line breaks kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith('//', i):
            j = text.find('\n', i)
            j = n if j < 0 else j
            i = j
        elif text.startswith('/*', i):
            j = text.find('*/', i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r'[^\n]', ' ', text[i:j]))
            i = j
        elif text.startswith('R"(', i):
            j = text.find(')"', i + 3)
            j = n if j < 0 else j + 2
            out.append(re.sub(r'[^\n]', ' ', text[i:j]))
            i = j
        elif c in '"\'':
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == '\\' else 1
            out.append(c + ' ' * (min(j, n) - i - 1) + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return ''.join(out)


def function_sizes(text):
    """(first line, lines, head) of every function body at namespace or class scope."""
    code = strip_code(text)
    scopes, results, start = [], [], 0
    for i, c in enumerate(code):
        if c == '{':
            head = code[start:i]
            inside_function = any(s[0] == 'function' for s in scopes)
            words = head.strip()
            if inside_function:
                kind = 'block'
            elif re.search(r'\b(namespace|class|struct|union|enum)\b', words) and '(' not in words:
                kind = 'scope'
            elif words.startswith('extern'):
                kind = 'scope'
            elif ')' in words and not re.search(r'=\s*$', words) and not words.endswith(','):
                kind = 'function'
            else:
                kind = 'block'
            first = code.count('\n', 0, start + len(head) - len(head.lstrip()))
            scopes.append((kind, first, words))
            start = i + 1
        elif c == '}':
            if scopes:
                kind, first, words = scopes.pop()
                if kind == 'function' and not any(s[0] == 'function' for s in scopes):
                    last = code.count('\n', 0, i)
                    results.append((first + 1, last - first + 1, words.split('\n')[-1].strip()))
            start = i + 1
        elif c == ';' and not (scopes and scopes[-1][0] == 'function'):
            start = i + 1
        elif c == ';':
            start = i + 1
    return results


def check_controllers(root, problems):
    control = os.path.join(root, 'plugins', 'control')
    names = sorted(d for d in os.listdir(control) if os.path.isdir(os.path.join(control, d)))
    files = [f for top in ('controllers', 'plugins', 'tools', 'python')
             for folder, _, fs in os.walk(os.path.join(root, top))
             for f in (os.path.relpath(os.path.join(folder, x), root) for x in sorted(fs))
             if f.endswith(('.h', '.cc', '.py', '.txt'))]
    for name in names:
        # DdfcSettings, ddfc_module, DDFC; joint_pd, JointPd
        pattern = re.compile('(?<![A-Za-z])' + name.replace('_', '_?'), re.I)
        own = (f'plugins/control/{name}/', f'controllers/{name}')
        naming = [f for f in files if not f.startswith(own) and pattern.search(read(root, f))]
        print(f'controller {name}: named by {len(naming)} file(s) outside its own: '
              + ', '.join(naming))
        if len(naming) > MAX_CONTROLLER_FILES:
            problems.append(f'controller: {name} is named by {len(naming)} files outside its own '
                            f'(at most {MAX_CONTROLLER_FILES}): {", ".join(naming)}')


def main():
    root, order = sys.argv[1], sys.argv[2:]
    problems = []
    files = [f for top in ('include', 'controllers', 'plugins', 'tools', 'python', 'tests')
             for f in sources(root, top)]
    graph = check_includes(root, order, files, problems)
    check_cycles(graph, problems)
    check_controllers(root, problems)
    for path in files:
        top = path.split('/')[0]
        if top == 'tests':
            continue
        text = read(root, path)
        if top in ('plugins', 'controllers'):
            for number, line in enumerate(text.split('\n'), 1):
                comment = line.find('//')
                if FLAG.search(line) or (comment >= 0 and FLAG_WORD.search(line[comment:])):
                    problems.append(f'no-flags: {path}:{number} names a command-line flag: {line.strip()}')
        for first, lines, head in function_sizes(text):
            if lines > MAX_FUNCTION_LINES:
                problems.append(f'function-size: {path}:{first} {head[:60]} has {lines} lines '
                                f'(at most {MAX_FUNCTION_LINES})')
        for number, line in enumerate(text.split('\n'), 1):
            comment = line.find('//')
            if comment < 0:
                continue
            if OUTSIDE.search(line[comment:]):
                problems.append(f'comments: {path}:{number} refers outside the repository: {line.strip()}')
            if line[comment:].startswith('///'):
                problems.append(f'comments: {path}:{number} uses /// (gymsim\'s doc comments are //)')
    for p in problems:
        print(p)
    print(f'layout: {len(files)} files, {len(problems)} problem(s)')
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())
