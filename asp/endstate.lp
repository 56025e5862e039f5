% The end state: at the horizon every job is done and every arm holds a tool (R2, R10).
% `query(t)` is true only for the horizon being solved.
%
% Reads:
%   step(S), done(S,t), begun(S,t), tail(S,L), arm(A,I), holds(A,K,t), run(A,J,t), lost(A)
% Defines:
%   query(t)           external: t is the horizon

#program step(t).
#external query(t).

% Test
:- query(t), step(S), not done(S,t).
% nothing, not even a tool change, runs past the horizon
:- query(t), run(_,_,t).
:- query(t), arm(A,_), holds(A,none,t), not lost(A).  % a lost arm keeps what it has (faults.lp)
% a step with L ticks of work from its start on must have begun by t-L
% (implied by the line above, stated for propagation)
:- query(t), tail(S,L), not begun(S,t-L).
