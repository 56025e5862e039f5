% Objectives below the makespan (docs/reference.md, Objectives): (2) fewest steps done by
% an arm that is not the part's first choice; (3) fewest primitives, moves and
% tool changes included. The makespan (level 1) is makespan.lp's or the
% horizon's.
%
% Formulation (docs/levels.md): every step starts exactly once in a plan
% (schedule.lp, endstate.lp), so level 2 has one tuple per step, true when an
% arm of rank above 1 starts it, and the steps' share of level 3 is the
% constant number of steps, a fact here, not one literal per start atom. The
% costs are those of counting every start: same optimum, same values; only the
% bound that branch and bound propagates is tighter.
%
% Reads:
%   step(S), start(A,J,t), rank(A,S,R), move_before(A,t), companion(J)
% Defines:
%   steps(N)           N steps to do, each one primitive (a constant of level 3)

% Define
steps(N) :- N = #count{ S : step(S) }.

% Optimize
#minimize{ N@1,steps : steps(N) }.

#program step(t).

% Optimize
#minimize{ 1@2,S : start(A,S,t), rank(A,S,R), R > 1 }.
#minimize{ 1@1,A,J,t : start(A,J,t), not step(J), not companion(J) }.
#minimize{ 1@1,A,t,move : move_before(A,t) }.
