% Serial mode: one primitive at a time in the whole robot, moves included
% (the seed's output; docs/reference.md, Rules R1-R10).
%
% Reads:
%   run(A,J,t), move_len(A,t,M)
% Defines: nothing; only constraints.

% Switch: one primitive at a time in the whole robot
% - value '0': both arms work in parallel
% - value '1': serial, as in the seed's listing
#const serial = 0.

#program step(t).

% Test
:- serial = 1, run(A,_,t), run(B,_,t), A < B.
% another arm works, or moves, while this one moves
:- serial = 1, move_len(A,t,M), run(B,_,t-I), B != A, I = 1..M.
:- serial = 1, move_len(A,t,M), move_before(B,t-I), B != A, I = 0..M-1.

