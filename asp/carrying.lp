% Carrying: a part picked up by a take is set down by the same arm, which in
% between only moves or waits (R7), or hands it over (R12, handover.lp).
%
% Reads:
%   carry(S1,S2), start(A,J,t), dur(J,D), passes(A,S2,t)
% Defines:
%   carrying(A,S2,t)   arm A holds the part that step S2 will set down, at tick t

#program step(t).

% Define
carrying(A,S2,t) :- carry(S1,S2), start(A,S1,t-D), dur(S1,D).
carrying(A,S2,t) :- carrying(A,S2,t-1), not start(A,S2,t-1), not passes(A,S2,t-1).

% Test
:- carrying(A,S2,t), start(A,J,t), J != S2, not passes(A,S2,t).
:- carrying(A,S2,t), start(B,S2,t), B != A.
