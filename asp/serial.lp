% Serial mode: one primitive at a time in the whole robot, moves included
% (the seed's output; docs/reference.md, Rules R1-R10).
%
% Reads:
%   run(A,J,t), move_before(A,t), move_len(A,t,M), companion(J)
% Defines:
%   work(A,t)          arm A runs a primitive of its own in tick t (a hand-over is the giver's)

% Switch: one primitive at a time in the whole robot
% - value '0': both arms work in parallel
% - value '1': serial, as in the seed's listing
#const serial = 0.

#program step(t).

% Define
work(A,t) :- serial = 1, run(A,J,t), not companion(J).

% Test
:- serial = 1, work(A,t), work(B,t), A < B.
% another arm works, or moves, while this one moves
:- serial = 1, move_len(A,t,M), run(B,_,t-I), B != A, I = 1..M.
:- serial = 1, move_len(A,t,M), move_before(B,t-I), B != A, I = 0..M-1.

