% Unbounded recursion that grows the stack.
grow(N, [N|T]) :- M is N + 1, grow(M, T).
if grow(0, L), L = [] then max_speed = highSpeed.
